"""Every binding of the module carries a docstring."""
import inspect

import colloco


def doc_text(member):
    """The docstring without pybind11's signature lines ("name(args) -> type")."""
    doc = getattr(member, "__doc__", None) or ""
    if isinstance(member, property):
        return doc.strip()
    lines = [l for l in doc.splitlines() if not (l.startswith(getattr(member, "__name__", "?") + "(")
                                                  or (l and l[0].isdigit() and ". " in l[:4]))]
    return "\n".join(lines).strip()


def undocumented():
    missing = []
    for name, obj in vars(colloco._colloco).items():
        if name.startswith("_") or not callable(obj):
            continue
        if not doc_text(obj):
            missing.append(name)
        if inspect.isclass(obj) and not issubclass(obj, BaseException):
            for attr, member in vars(obj).items():
                if attr.startswith("_") and attr not in ("__init__", "__repr__"):
                    continue
                if not doc_text(member):
                    missing.append(f"{name}.{attr}")
    return missing


def test_every_binding_has_a_docstring():
    assert undocumented() == []


def test_the_docstring_check_finds_a_missing_one():
    def bare():
        pass

    assert doc_text(bare) == "" and doc_text(property(lambda self: 0)) == ""
    assert doc_text(colloco.aba).startswith("Forward dynamics")
