"""Every array method against the reference data (tests/data/reference, tests/data/urdf) to
1e-10, one state at a time and as one batch of every case."""

import numpy as np
import pytest

import serialink as sl
from conftest import REFERENCE, TOL, URDF, load_json, rel_err, stack, urdf_files


def check(single, batched, cases, want, what):
    """`single(case)` per case and `batched()` at once against `want(case)`."""
    for k, case in enumerate(cases):
        err = rel_err(single(case), want(case))
        assert err < TOL, f"{what} case {k}: rel err {err:e}"
    got = batched()
    expected = np.array([want(c) for c in cases])
    assert got.shape == expected.shape, what
    err = rel_err(got, expected)
    assert err < TOL, f"{what} batched: rel err {err:e}"


def check_method(method, inputs, cases, key, **kwargs):
    """`method(*inputs, **kwargs)` of the reference inputs `inputs` (keys of a case), per case
    and on all cases stacked, against the reference key `key`."""
    stacked = {k: stack(cases, k) for k in inputs}
    check(
        lambda c: method(*(c[k] for k in inputs), **kwargs),
        lambda: method(*(stacked[k] for k in inputs), **kwargs),
        cases,
        lambda c: c[key],
        key,
    )


def test_fk_and_jacobian(reference):
    robot, cases, _ = reference
    check_method(robot.fk, ("q",), cases, "T")
    check_method(robot.jacobian, ("q",), cases, "J")


@pytest.mark.parametrize("rigid", [False, True], ids=["full", "rigid"])
def test_dynamics(reference, rigid):
    robot, cases, _ = reference
    sfx = "_rigid" if rigid else ""
    Q, QD = stack(cases, "q"), stack(cases, "qd")
    # each method with the reference inputs it reads and the key of its result
    for method, inputs, key in (
        (robot.rnea, ("q", "qd", "qdd"), "tau"),
        (robot.mass_matrix, ("q",), "M"),
        (robot.forward_dynamics, ("q", "qd", "tau_in"), "qdd_fd"),
    ):
        check_method(method, inputs, cases, key + sfx, rigid=rigid)
    # tau = M qdd + bias: the bias torques are the reference tau less M qdd
    check(
        lambda c: robot.bias(c["q"], c["qd"], rigid=rigid),
        lambda: robot.bias(Q, QD, rigid=rigid),
        cases,
        lambda c: np.array(c["tau" + sfx]) - np.array(c["M" + sfx]) @ np.array(c["qdd"]),
        "bias" + sfx,
    )


def test_gravity_torques(reference):
    robot, cases, _ = reference
    check_method(robot.gravity_torques, ("q",), cases, "gravity_torque")


DERIVATIVES = sorted((REFERENCE / "derivatives").glob("*.derivatives.json"))


@pytest.mark.parametrize("path", DERIVATIVES, ids=lambda p: p.name.split(".")[0])
@pytest.mark.parametrize("rigid", [False, True], ids=["full", "rigid"])
def test_derivatives(path, rigid):
    name = path.name.split(".")[0]
    robot = sl.Robot.load(str(REFERENCE / f"{name}.json"))
    cases = load_json(REFERENCE / f"{name}.json")["cases"]
    want = load_json(path)["cases"]
    # Pinocchio's augmented full-rotor model is noisier (rnea-dynamics' tests: up to 8.6e-10
    # of the largest entry, where ours agree with exact differences to ~1e-13)
    full_rotor = load_json(REFERENCE / f"{name}.json").get("rotor_model") == "full"
    sfx = "_rigid" if rigid else ""
    Q, QD, QDD, TAU = (stack(cases, k) for k in ("q", "qd", "qdd", "tau_in"))
    inv = robot.derivatives(Q, QD, QDD, rigid=rigid)
    fwd = robot.forward_dynamics_derivatives(Q, QD, TAU, rigid=rigid)
    checked = 0
    for k, (case, w) in enumerate(zip(cases, want)):
        one = robot.derivatives(case["q"], case["qd"], case["qdd"], rigid=rigid)
        for key, got_batch, got_one in [
            ("dtau_dq", inv["dtau_dq"][k], one["dtau_dq"]),
            ("dtau_dqd", inv["dtau_dqd"][k], one["dtau_dqd"]),
            ("dqdd_dq", fwd["dqdd_dq"][k], None),
            ("dqdd_dqd", fwd["dqdd_dqd"][k], None),
            ("dqdd_dtau", fwd["dqdd_dtau"][k], None),
        ]:
            if key + sfx not in w:
                continue
            for got in (got_batch, got_one):
                if got is not None:
                    err = rel_err(got, w[key + sfx])
                    tol = 1e-9 if full_rotor and not rigid and key != "dqdd_dtau" else TOL
                    assert err < tol, f"{path.name} case {k} {key}{sfx}: rel err {err:e}"
                    checked += 1
        assert rel_err(inv["tau"][k], case["tau" + sfx]) < TOL
        assert rel_err(fwd["qdd"][k], case["qdd_fd" + sfx]) < TOL
    assert checked > 0


@pytest.mark.parametrize("path", urdf_files(), ids=lambda p: p.stem)
@pytest.mark.parametrize("convention", ["modified", "standard"])
def test_urdf(path, convention):
    ref = load_json(path)
    urdf = URDF / ref["urdf"]
    robot = sl.Robot.load(str(urdf), tip=ref["tip"], convention=convention)
    text = sl.Robot.from_urdf_string(urdf.read_text(), tip=ref["tip"], convention=convention)
    assert text.to_toml() == robot.to_toml()
    assert robot.convention == convention
    cases = ref["cases"]
    Q, QD = (stack(cases, k) for k in ("q", "qd"))
    check_method(robot.fk, ("q",), cases, "T")
    check_method(robot.jacobian, ("q",), cases, "J")
    check_method(robot.rnea, ("q", "qd", "qdd"), cases, "tau_rigid", rigid=True)
    check_method(robot.mass_matrix, ("q",), cases, "M_rigid", rigid=True)
    check_method(robot.gravity_torques, ("q",), cases, "gravity_torque")
    check(
        lambda c: robot.bias(c["q"], c["qd"], rigid=True) - robot.gravity_torques(c["q"]),
        lambda: robot.bias(Q, QD, rigid=True) - robot.gravity_torques(Q),
        cases,
        lambda c: c["coriolis_torque"],
        "coriolis_torque",
    )
    if "qdd_fd_rigid" in cases[0]:
        check_method(robot.forward_dynamics, ("q", "qd", "tau_in"), cases, "qdd_fd_rigid", rigid=True)


def test_ik_reaches_reference_poses(reference):
    robot, cases, path = reference
    if robot.dof < 6:
        pytest.skip("a 6-D pose task needs six joints (planar arms and pendulums have fewer)")
    # case 0 is q = 0, which may lie outside the joint limits the solver respects
    cases = cases[1:]
    Q = stack(cases, "q")
    targets = np.array([c["T"] for c in cases])
    q0 = Q + 0.05
    q, converged, err = robot.ik(targets, q0)
    assert q.shape == Q.shape and converged.shape == (len(cases),) and err.shape == (len(cases),)
    assert converged.all(), f"{path.stem}: not converged {np.flatnonzero(~converged)}"
    assert err.max() < 1e-8
    assert rel_err(robot.fk(q), targets) < 1e-8
    # one target at a time gives the same solutions
    for k in range(3):
        qk, ck, ek = robot.ik(targets[k], q0[k])
        assert isinstance(ck, bool) and isinstance(ek, float)
        np.testing.assert_array_equal(qk, q[k])
