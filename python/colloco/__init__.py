"""colloco: rigid-body dynamics with exact derivatives, trajectory optimisation by direct
collocation (Ipopt), and validation of the plans in MuJoCo. See help() of each function."""
from ._colloco import *  # noqa: F401,F403
from ._colloco import __doc__ as _native_doc, __version__  # noqa: F401
