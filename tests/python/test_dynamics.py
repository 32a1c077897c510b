"""The dynamics bindings against the `colloco dynamics` CLI (the same C++ code): equal bit for
bit, and the checks on bad input."""
import json

import numpy as np
import pytest

import colloco

MODELS = [("kick_leg/leg.urdf", False), ("quadruped/quadruped.urdf", True)]


def random_state(model, rng):
    q = rng.uniform(-1.0, 1.0, model.nv)
    v = rng.uniform(-2.0, 2.0, model.nv)
    tau = rng.uniform(-5.0, 5.0, model.nv)
    return q, v, tau


@pytest.mark.parametrize("urdf,floating", MODELS)
def test_dynamics_equal_cli_bit_for_bit(source_dir, cli, tmp_path, urdf, floating):
    path = source_dir / "models" / urdf
    model = colloco.Model.from_urdf(str(path), floating_base=floating)
    q, v, tau = random_state(model, np.random.default_rng(7))
    names = model.joint_names
    state = {k: dict(zip(names, x.tolist())) for k, x in (("q", q), ("v", v), ("tau", tau))}
    state_file = tmp_path / "state.json"
    state_file.write_text(json.dumps(state))  # Python's repr of a float round-trips exactly
    args = ["dynamics", "--model", path, "--state", state_file, "--mass-matrix", "--derivatives"]
    if floating:
        args.append("--floating-base")
    out = json.loads(cli(*args).stdout)
    assert out["joints"] == names

    data = colloco.Data(model)
    qdd = colloco.aba(model, data, q, v, tau).copy()
    M = colloco.crba(model, data, q).copy()
    bias = colloco.nonlinear_effects(model, data, q, v).copy()
    fresh = colloco.Data(model)
    dq, dv, dtau = colloco.aba_derivatives(model, fresh, q, v, tau)

    # exact equality: the same compiled code on the same doubles (JSON keeps every bit)
    assert np.array_equal(qdd, [out["qdd"][n] for n in names])
    assert np.array_equal(bias, [out["bias"][n] for n in names])
    assert np.array_equal(M, np.array(out["mass_matrix"]))
    assert np.array_equal(dq, np.array(out["dqdd_dq"]))
    assert np.array_equal(dv, np.array(out["dqdd_dv"]))
    assert np.array_equal(dtau, np.array(out["dqdd_dtau"]))
    # and the comparison can fail: one ulp off is detected
    assert not np.array_equal(np.nextafter(qdd, np.inf), [out["qdd"][n] for n in names])


def test_views_share_memory_and_inputs_are_not_copied():
    model = colloco.Model.from_urdf_string(SLIDER_PAIR)
    data = colloco.Data(model)
    q = np.zeros(model.nv)
    qdd = colloco.aba(model, data, q, q, np.ones(model.nv))
    assert np.shares_memory(qdd, data.qdd)  # a view of the Data, no copy
    assert not qdd.flags.writeable
    first = qdd.copy()
    second = colloco.aba(model, data, q, q, 2.0 * np.ones(model.nv)).copy()
    assert np.array_equal(qdd, second) and not np.array_equal(qdd, first)  # the next call's
    assert colloco.aba(model, data, q, q, np.ones(model.nv)) is qdd  # one view per result
    # lists and other dtypes are converted; the view outlives its Data
    kept = colloco.aba(model, colloco.Data(model), [0, 0], [0, 0], [1, 1])
    assert np.array_equal(kept, first)


def test_rnea_inverts_aba_and_derivatives_match_differences(source_dir):
    model = colloco.Model.from_urdf(str(source_dir / "models/kick_leg/leg.urdf"))
    data = colloco.Data(model)
    q, v, tau = random_state(model, np.random.default_rng(3))
    qdd = colloco.aba(model, data, q, v, tau).copy()
    back = colloco.rnea(model, data, q, v, qdd).copy()
    # rounding of two O(n) recursions on a two-link leg: far below 1e-9
    assert np.max(np.abs(back - tau)) < 1e-9
    dq, _, _ = colloco.aba_derivatives(model, data, q, v, tau)
    dq = dq.copy()
    h = 1e-6
    fd = np.empty_like(dq)
    for j in range(model.nv):
        e = np.zeros(model.nv)
        e[j] = h
        plus = colloco.aba(model, data, q + e, v, tau).copy()  # a view: copy before the next call
        fd[:, j] = (plus - colloco.aba(model, data, q - e, v, tau)) / (2 * h)
    # central differences: truncation O(h^2 |qddd|) ~ 1e-12 plus rounding 1e-16 |qdd| / h ~ 1e-10
    assert np.max(np.abs(fd - dq)) < 1e-6 * max(1.0, np.max(np.abs(dq)))


def test_kinematics_frames_and_jacobians(source_dir):
    model = colloco.Model.from_urdf(str(source_dir / "models/kick_leg/leg.urdf"))
    data = colloco.Data(model)
    q, v, _ = random_state(model, np.random.default_rng(5))
    frame = model.frame_names[-1]
    colloco.forward_kinematics(model, data, q, v)
    T = colloco.frame_placement(model, data, frame)
    assert T.shape == (4, 4) and np.allclose(T[:3, :3] @ T[:3, :3].T, np.eye(3))
    J = colloco.frame_jacobian(model, data, frame)
    assert J.shape == (6, model.nv)
    # [omega; pdot] = J v, both from the same kinematics: rounding only
    assert np.allclose(colloco.frame_velocity(model, data, frame), J @ v, atol=1e-12)
    assert np.array_equal(colloco.frame_point_jacobian(model, data, frame), J[3:])
    com = colloco.center_of_mass(model, data)
    assert com.shape == (3,) and data.mass > 0


def test_bad_input_raises():
    model = colloco.Model.from_urdf_string(SLIDER_PAIR)
    data = colloco.Data(model)
    with pytest.raises(ValueError, match="q: expected 2 values"):
        colloco.aba(model, data, np.zeros(3), np.zeros(2), np.zeros(2))
    with pytest.raises(ValueError, match="tau: expected a 1-D array"):
        colloco.aba(model, data, np.zeros(2), np.zeros(2), np.zeros((2, 1)))
    with pytest.raises(KeyError, match="unknown frame 'nope'"):
        colloco.frame_placement(model, data, "nope")
    with pytest.raises(KeyError, match="unknown joint 'nope'"):
        model.joint_index("nope")
    with pytest.raises(ValueError, match="another model"):
        colloco.aba(model, colloco.Data(colloco.Model.from_urdf_string(ONE_SLIDER)),
                    np.zeros(2), np.zeros(2), np.zeros(2))


def test_bad_urdf_raises_with_the_cli_message(tmp_path, cli):
    bad = tmp_path / "broken.urdf"
    bad.write_text("<robot name='x'><link name='a'/><joint name='j' type='revolute'>"
                   "<parent link='a'/><child link='missing'/></joint></robot>")
    with pytest.raises(colloco.ModelError) as err:
        colloco.Model.from_urdf(str(bad))
    assert str(bad) in str(err.value)
    proc = cli("model", bad, check=False)
    assert proc.returncode == 2
    assert proc.stderr.strip() == f"colloco: error: {err.value}"
    with pytest.raises(colloco.ModelError, match="nonexistent.urdf"):
        colloco.Model.from_urdf(str(tmp_path / "nonexistent.urdf"))
    with pytest.raises(colloco.ModelError, match="nope"):
        colloco.Model.from_urdf_string(SLIDER_PAIR, locked_joints={"nope": 0.0})


ONE_SLIDER = """<robot name="one"><link name="rail"/>
<link name="m1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="a" type="prismatic"><parent link="rail"/><child link="m1"/><axis xyz="1 0 0"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""

SLIDER_PAIR = """<robot name="pair"><link name="rail"/>
<link name="m1"><inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<link name="m2"><inertial><mass value="2"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial></link>
<joint name="a" type="prismatic"><parent link="rail"/><child link="m1"/><axis xyz="1 0 0"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<joint name="b" type="prismatic"><parent link="m1"/><child link="m2"/><axis xyz="0 1 0"/>
<limit lower="-1" upper="1" effort="1" velocity="1"/></joint></robot>"""
