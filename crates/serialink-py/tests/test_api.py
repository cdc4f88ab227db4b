"""Shapes, conversions, errors, loading, pickling and threads."""

import copy
import pathlib
import pickle
import sys
import threading
import time

import numpy as np
import pytest

import serialink as sl
from conftest import REFERENCE, URDF, rel_err

RNG = np.random.default_rng(7)


@pytest.fixture(scope="module")
def puma():
    return sl.Robot.load("puma560")


def states(robot, rows):
    return [RNG.uniform(-1.0, 1.0, (rows, robot.dof)) for _ in range(3)]


# --- shapes ---------------------------------------------------------------------------------


def test_shapes_mirror_the_leading_dimension(puma):
    n = puma.dof
    for rows in (0, 1, 5):
        q, qd, qdd = states(puma, rows)
        assert puma.fk(q).shape == (rows, 4, 4)
        assert puma.jacobian(q).shape == (rows, 6, n)
        assert puma.rnea(q, qd, qdd).shape == (rows, n)
        assert puma.gravity_torques(q).shape == (rows, n)
        assert puma.bias(q, qd).shape == (rows, n)
        assert puma.mass_matrix(q).shape == (rows, n, n)
        assert puma.forward_dynamics(q, qd, qdd).shape == (rows, n)
        d = puma.derivatives(q, qd, qdd)
        assert d["dtau_dq"].shape == (rows, n, n) and d["coulomb_kink"].shape == (rows, n)
        f = puma.forward_dynamics_derivatives(q, qd, qdd)
        assert f["dqdd_dtau"].shape == (rows, n, n) and f["qdd"].shape == (rows, n)
    q = np.zeros(n)
    assert puma.fk(q).shape == (4, 4)
    assert puma.jacobian(q).shape == (6, n)
    assert puma.mass_matrix(q).shape == (n, n)
    assert puma.rnea(q, q, q).shape == (n,)


def test_batch_rows_equal_single_states(puma):
    """The batch kernels (rows of (N, n)) against the scalar kernels ((n,)), 1e-14 relative."""
    q, qd, qdd = states(puma, 7)
    batched = {
        "fk": puma.fk(q),
        "jacobian": puma.jacobian(q),
        "rnea": puma.rnea(q, qd, qdd),
        "rnea_rigid": puma.rnea(q, qd, qdd, rigid=True),
        "gravity": puma.gravity_torques(q),
        "bias": puma.bias(q, qd),
        "bias_rigid": puma.bias(q, qd, rigid=True),
        "M": puma.mass_matrix(q),
        "M_rigid": puma.mass_matrix(q, rigid=True),
        "fd": puma.forward_dynamics(q, qd, qdd),
        "fd_rigid": puma.forward_dynamics(q, qd, qdd, rigid=True),
    }
    for k in range(len(q)):
        single = {
            "fk": puma.fk(q[k]),
            "jacobian": puma.jacobian(q[k]),
            "rnea": puma.rnea(q[k], qd[k], qdd[k]),
            "rnea_rigid": puma.rnea(q[k], qd[k], qdd[k], rigid=True),
            "gravity": puma.gravity_torques(q[k]),
            "bias": puma.bias(q[k], qd[k]),
            "bias_rigid": puma.bias(q[k], qd[k], rigid=True),
            "M": puma.mass_matrix(q[k]),
            "M_rigid": puma.mass_matrix(q[k], rigid=True),
            "fd": puma.forward_dynamics(q[k], qd[k], qdd[k]),
            "fd_rigid": puma.forward_dynamics(q[k], qd[k], qdd[k], rigid=True),
        }
        for key, v in single.items():
            assert rel_err(batched[key][k], v) < 1e-14, f"{key} row {k}"


def test_cross_checks(puma):
    """rnea(q, qd, FD(q, qd, tau)) = tau; M column i = rnea(q, 0, e_i) - rnea(q, 0, 0)."""
    q, qd, tau = states(puma, 4)
    qdd = puma.forward_dynamics(q, qd, tau)
    assert rel_err(puma.rnea(q, qd, qdd), tau) < 1e-10
    m = puma.mass_matrix(q[0])
    zero = np.zeros(puma.dof)
    g = puma.rnea(q[0], zero, zero)
    for i in range(puma.dof):
        e = np.eye(puma.dof)[i]
        # no friction at qd = 0, so the column is exact
        assert rel_err(puma.rnea(q[0], zero, e) - g, m[:, i]) < 1e-12


# --- conversions ----------------------------------------------------------------------------


def test_array_likes_are_converted_once(puma):
    q = RNG.uniform(-1, 1, (6, puma.dof))
    want = puma.fk(q)
    fortran = np.asfortranarray(q)
    strided = np.zeros((6, 2 * puma.dof))
    strided[:, ::2] = q
    np.testing.assert_array_equal(puma.fk(fortran), want)
    np.testing.assert_array_equal(puma.fk(strided[:, ::2]), want)
    np.testing.assert_array_equal(puma.fk(q.tolist()), want)
    np.testing.assert_array_equal(puma.fk(q.astype(np.float32)), puma.fk(q.astype(np.float32).astype(float)))
    ints = np.arange(puma.dof)
    np.testing.assert_array_equal(puma.fk(ints), puma.fk(ints.astype(float)))
    readonly = q.copy()
    readonly.setflags(write=False)
    np.testing.assert_array_equal(puma.fk(readonly), want)


def test_inputs_are_not_modified(puma):
    q, qd, qdd = states(puma, 3)
    copies = [x.copy() for x in (q, qd, qdd)]
    puma.rnea(q, qd, qdd)
    puma.ik(puma.fk(q), q)
    for a, b in zip((q, qd, qdd), copies):
        np.testing.assert_array_equal(a, b)


# --- errors ---------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "shape", [(5,), (7,), (2, 5), (6, 1), (2, 3, 6), (), (0,)], ids=lambda s: "x".join(map(str, s)) or "scalar"
)
def test_bad_shapes_are_value_errors(puma, shape):
    with pytest.raises(ValueError, match="shape"):
        puma.fk(np.zeros(shape))


def test_mismatched_rows_are_value_errors(puma):
    with pytest.raises(ValueError, match="same number of states"):
        puma.rnea(np.zeros((3, 6)), np.zeros((4, 6)), np.zeros((3, 6)))
    with pytest.raises(ValueError, match="same number of states"):
        puma.rnea(np.zeros(6), np.zeros((2, 6)), np.zeros((3, 6)))


@pytest.mark.parametrize(
    "bad",
    [np.array(["a"] * 6), np.zeros(6, dtype=complex), np.zeros(6, dtype=bool), np.array([None] * 6), "abcdef"],
    ids=["str", "complex", "bool", "object", "text"],
)
def test_bad_dtypes_are_type_errors(puma, bad):
    with pytest.raises(TypeError, match="dtype"):
        puma.fk(bad)


def test_ragged_lists_are_errors(puma):
    with pytest.raises((TypeError, ValueError)):
        puma.fk([[0.0] * 6, [0.0] * 5])


@pytest.mark.parametrize("value", [np.nan, np.inf, -np.inf])
def test_non_finite_inputs_name_the_row(puma, value):
    q, qd, qdd = states(puma, 50)
    qd[37, 2] = value
    with pytest.raises(ValueError, match=r"row 37: `qd\[2\]` is not finite"):
        puma.rnea(q, qd, qdd)
    with pytest.raises(ValueError, match=r"`qd\[2\]` is not finite"):
        puma.rnea(q[37], qd[37], qdd[37])
    q[11, 4] = value
    for call in (puma.fk, puma.jacobian, puma.mass_matrix, puma.gravity_torques):
        with pytest.raises(ValueError, match=r"row 11: `q\[4\]` is not finite"):
            call(q)


def test_overflowing_results_are_errors(puma):
    q = np.zeros((3, 6))
    qd = np.zeros((3, 6))
    qd[2] = 1e200  # qd^2 overflows
    with pytest.raises(ValueError, match="row 2: the result is not finite"):
        puma.rnea(q, qd, q)
    with pytest.raises(ValueError, match="the result is not finite"):
        puma.rnea(q[2], qd[2], q[2])


def test_ik_errors(puma):
    t = puma.fk(np.zeros(6))
    bad = t.copy()
    bad[3, 3] = 2.0
    with pytest.raises(ValueError, match="last row"):
        puma.ik(bad)
    with pytest.raises(ValueError, match=r"row 1: .*last row"):
        puma.ik(np.stack([t, bad]))
    with pytest.raises(ValueError, match="preset"):
        puma.ik(t, preset="quick")
    with pytest.raises(ValueError, match="shape"):
        puma.ik(np.zeros((3, 3)))
    with pytest.raises(ValueError, match="starts"):
        puma.ik(np.stack([t, t, t]), np.zeros((2, 6)))
    nan = t.copy()
    nan[0, 3] = np.nan
    with pytest.raises(ValueError, match="row 0"):
        puma.ik(nan[None])


def test_ik_shared_start_and_presets(puma):
    q_ref = RNG.uniform(-0.5, 0.5, (4, 6))
    targets = puma.fk(q_ref)
    for preset in ("precise", "fast"):
        q, ok, err = puma.ik(targets, q_ref[0] + 0.1, preset=preset)
        assert ok.all() and q.shape == (4, 6)
        assert rel_err(puma.fk(q), targets) < (1e-8 if preset == "precise" else 1e-5)
    q, ok, err = puma.ik(targets[0])
    assert q.shape == (6,) and isinstance(ok, bool)


# --- loading and text -----------------------------------------------------------------------


def test_load_every_kind_of_robot(tmp_path):
    for name in sl.builtin_names():
        if "<" not in name:
            assert sl.Robot.load(name).name
    assert sl.Robot.load("planar12").dof == 12
    puma = sl.Robot.load("puma560")
    toml = tmp_path / "arm.toml"
    toml.write_text(puma.to_toml())
    js = tmp_path / "arm.json"
    js.write_text(puma.to_json())
    for path in (toml, js, str(toml)):
        r = sl.Robot.load(path)
        assert r.to_toml() == puma.to_toml()
    ref = sl.Robot.load(REFERENCE / "panda.json")
    assert ref.to_toml() == sl.Robot.from_json((REFERENCE / "panda.json").read_text()).to_toml()
    urdf = sl.Robot.load(URDF / "ur5.urdf", tip="tool0")
    assert urdf.dof == 6 and urdf.convention == "modified"
    assert sl.Robot.load(URDF / "ur5.urdf", tip="tool0", convention="standard").convention == "standard"
    assert sl.Robot.from_toml(puma.to_toml()).to_toml() == puma.to_toml()
    back = sl.Robot.from_urdf_string(puma.to_urdf())
    q = RNG.uniform(-1, 1, (3, 6))
    assert rel_err(back.fk(q), puma.fk(q)) < 1e-12
    assert rel_err(back.rnea(q, q, q), puma.rnea(q, q, q)) < 1e-10


def test_robot_properties():
    panda = sl.Robot.load("panda")
    assert panda.dof == 7 and panda.name == "panda" and len(panda.joint_names) == 7
    np.testing.assert_array_equal(panda.gravity, [0.0, 0.0, -9.81])
    assert panda.qlim.shape == (7, 2) and (panda.qlim[:, 0] < panda.qlim[:, 1]).all()
    assert "panda" in repr(panda)


def test_model_errors(tmp_path):
    assert issubclass(sl.ModelError, ValueError)
    with pytest.raises(sl.ModelError, match="unknown robot"):
        sl.Robot.load("no_such_robot")
    with pytest.raises(sl.ModelError):
        sl.Robot.load(tmp_path / "missing.toml")
    bad = tmp_path / "bad.toml"
    bad.write_text('name = "x"\nconvention = "standard"\njoints = [ { a = "one" } ]\n')
    with pytest.raises(sl.ModelError, match="bad.toml"):
        sl.Robot.load(bad)
    with pytest.raises(sl.ModelError, match="line"):
        sl.Robot.from_toml("name = \n")
    with pytest.raises(sl.ModelError):
        sl.Robot.from_json("{")
    with pytest.raises(sl.ModelError):
        sl.Robot.from_urdf_string("<robot name='x'></robot>")
    with pytest.raises(sl.ModelError, match="leaf|leaves|tip"):
        sl.Robot.load(URDF / "ur5.urdf", tip="no_such_link")
    with pytest.raises(ValueError, match="URDF"):
        sl.Robot.load("puma560", tip="link6")
    with pytest.raises(ValueError, match="convention"):
        sl.Robot.load(URDF / "ur5.urdf", tip="tool0", convention="craig")


def test_a_name_without_a_path_is_a_builtin(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "puma560").write_text("not a robot")
    assert sl.Robot.load("puma560").dof == 6  # the built-in, not the file
    with pytest.raises(sl.ModelError):
        sl.Robot.load("./puma560")


# --- pickling and threads -------------------------------------------------------------------


@pytest.mark.parametrize("name", ["puma560", "panda", "ur5"])
def test_pickling_round_trips(name):
    robot = sl.Robot.load(URDF / "ur5.urdf", tip="tool0") if name == "ur5" else sl.Robot.load(name)
    for back in (pickle.loads(pickle.dumps(robot)), copy.deepcopy(robot), copy.copy(robot)):
        assert back.to_toml() == robot.to_toml()
        q, qd, qdd = states(robot, 5)
        np.testing.assert_array_equal(back.rnea(q, qd, qdd), robot.rnea(q, qd, qdd))
        np.testing.assert_array_equal(back.fk(q), robot.fk(q))


def test_two_threads_at_once(puma):
    q, qd, qdd = states(puma, 20000)
    want_tau = puma.rnea(q, qd, qdd)
    want_m = puma.mass_matrix(q)
    results, errors = {}, []

    def run(key, f):
        try:
            for _ in range(3):
                results[key] = f()
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [
        threading.Thread(target=run, args=("tau", lambda: puma.rnea(q, qd, qdd))),
        threading.Thread(target=run, args=("M", lambda: puma.mass_matrix(q))),
    ]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors
    np.testing.assert_array_equal(results["tau"], want_tau)
    np.testing.assert_array_equal(results["M"], want_m)


def test_batches_release_the_gil(puma):
    """While one thread is inside one long batch call, another thread keeps running Python."""
    q = RNG.uniform(-1.0, 1.0, (4000, 6))
    targets = puma.fk(q)
    window = {}

    def work():
        window["start"] = time.perf_counter()
        puma.ik(targets, q + 0.3)
        window["end"] = time.perf_counter()

    ticks = []
    t = threading.Thread(target=work)
    t.start()
    while t.is_alive():
        ticks.append(time.perf_counter())
    t.join()
    start, end = window["start"], window["end"]
    margin = 0.1 * (end - start)
    inside = [x for x in ticks if start + margin < x < end - margin]
    # with the GIL held during the call the main thread could not tick inside it at all
    assert end - start > 0.02
    assert len(inside) > 100, f"{len(inside)} ticks in {end - start:.3f} s"


def _pool_threads():
    """The names of this process's threads that serialink's own pool started (Linux)."""
    names = []
    for task in pathlib.Path("/proc/self/task").iterdir():
        try:
            names.append((task / "comm").read_text().strip())
        except OSError:  # pragma: no cover - a thread that just ended
            pass
    return [n for n in names if n.startswith("serialink-")]


def test_the_number_of_threads_is_settable(puma):
    q, qd, qdd = states(puma, 5000)
    default = sl.num_threads()
    assert default >= 1
    want = puma.rnea(q, qd, qdd), puma.mass_matrix(q), puma.fk(q)
    want_ik = puma.ik(want[2][:50])
    try:
        for k in (1, 3):
            sl.set_num_threads(k)
            assert sl.num_threads() == k
            got = puma.rnea(q, qd, qdd), puma.mass_matrix(q), puma.fk(q)
            for g, w in zip(got, want):
                np.testing.assert_array_equal(g, w)
            if sys.platform.startswith("linux"):
                assert len(_pool_threads()) >= k
        # IK and the out= form run on the pool too
        sl.set_num_threads(2)
        out = np.empty((5000, 6))
        assert puma.rnea(q, qd, qdd, out=out) is out
        np.testing.assert_array_equal(out, want[0])
        for g, w in zip(puma.ik(want[2][:50]), want_ik):
            np.testing.assert_array_equal(g, w)
        for bad in (0, -2, 10**6):
            with pytest.raises(ValueError, match="from 1 to 4096"):
                sl.set_num_threads(bad)
        assert sl.num_threads() == 2, "a refused size keeps the pool"
    finally:
        sl.set_num_threads(None)
    assert sl.num_threads() == default


def test_derivative_batches_run_in_parallel_tasks_with_the_same_results(puma):
    q, qd, qdd = states(puma, 37)  # not a multiple of the rows per task
    try:
        sl.set_num_threads(1)
        want = puma.derivatives(q, qd, qdd), puma.forward_dynamics_derivatives(q, qd, qdd)
        sl.set_num_threads(3)
        got = puma.derivatives(q, qd, qdd), puma.forward_dynamics_derivatives(q, qd, qdd)
        for g, w in zip(got, want):
            assert set(g) == set(w)
            for k in w:
                np.testing.assert_array_equal(g[k], w[k], err_msg=k)
        # each row is the single state's result
        for r in (0, 17, 36):
            one = puma.forward_dynamics_derivatives(q[r], qd[r], qdd[r])
            for k in one:
                np.testing.assert_array_equal(got[1][k][r], one[k], err_msg=f"{k} row {r}")
        # the lowest bad row is named, whichever task meets it first
        bad = qd.copy()
        bad[30, 1] = np.nan
        bad[5, 4] = np.inf
        for f in (puma.derivatives, puma.forward_dynamics_derivatives):
            with pytest.raises(ValueError, match="row 5"):
                f(q, bad, qdd)
    finally:
        sl.set_num_threads(None)


def test_long_calls_name_rows_past_their_first_block(puma):
    # batch calls run in blocks (65536 rows, 16384 for derivatives, 4096 IK targets): a bad
    # row in a later block is named by its row in the whole call
    q, qd, qdd = states(puma, 70_001)
    qd[70_000, 3] = np.nan
    with pytest.raises(ValueError, match="row 70000"):
        puma.rnea(q, qd, qdd)
    with pytest.raises(ValueError, match="row 70000"):
        puma.rnea(q, qd, qdd, out=np.empty((70_001, 6)))
    short = qd[:20_001].copy()
    short[20_000, 1] = np.inf
    with pytest.raises(ValueError, match="row 20000"):
        puma.derivatives(q[:20_001], short, qdd[:20_001])
    targets = puma.fk(q[:5000])
    targets[4500, 0, 3] = np.inf
    with pytest.raises(ValueError, match="row 4500"):
        puma.ik(targets)
    # and the blocks join up: each row as the batch kernels give it in a batch of its own
    q, qd, qdd = states(puma, 70_000)
    tau = puma.rnea(q, qd, qdd)
    for r in (0, 65_535, 65_536, 69_999):
        np.testing.assert_array_equal(tau[r], puma.rnea(q[r : r + 1], qd[r : r + 1], qdd[r : r + 1])[0])


def test_ctrl_c_stops_a_long_batch_call_within_a_block(puma):
    """KeyboardInterrupt during a call raises after the block it arrives in, not at the end."""
    import _thread

    targets = puma.fk(RNG.uniform(-1.0, 1.0, (4096, 6)))
    try:
        sl.set_num_threads(1)
        t0 = time.perf_counter()
        puma.ik(targets)
        block = time.perf_counter() - t0  # one block of IK targets on one thread
        many = np.tile(targets, (40, 1, 1))  # 40 blocks
        timer = threading.Timer(block, _thread.interrupt_main)
        t0 = time.perf_counter()
        timer.start()
        with pytest.raises(KeyboardInterrupt):
            puma.ik(many)
        elapsed = time.perf_counter() - t0
        timer.join()
    finally:
        sl.set_num_threads(None)
    # the whole call would take ~40 blocks; it stopped after a few
    assert elapsed < 10 * block, f"{elapsed:.2f} s for blocks of {block:.3f} s"


def test_one_state_calls_from_two_threads_share_the_kept_workspaces(puma):
    # one-state calls keep their scalar workspaces between calls; a second thread that finds
    # them in use computes with fresh ones: the values are the same either way
    q, qd, qdd = states(puma, 200)
    want = [(puma.rnea(q[r], qd[r], qdd[r]), puma.fk(q[r]), puma.forward_dynamics(q[r], qd[r], qdd[r])) for r in range(200)]
    errors = []

    def run():
        try:
            for _ in range(5):
                for r in range(200):
                    got = puma.rnea(q[r], qd[r], qdd[r]), puma.fk(q[r]), puma.forward_dynamics(q[r], qd[r], qdd[r])
                    for g, w in zip(got, want[r]):
                        np.testing.assert_array_equal(g, w)
        except Exception as e:  # pragma: no cover - reported below
            errors.append(e)

    threads = [threading.Thread(target=run) for _ in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    assert not errors, errors[0]


def test_one_state_derivatives_reuse_the_kept_workspace_with_the_batch_rows_results(puma):
    # a one-state derivatives call runs on the calling thread with the Robot's kept workspace:
    # inverse, forward, rigid and full, and a refused state between them, each as its row of
    # one batch call
    q, qd, qdd = states(puma, 12)
    calls = [
        lambda *x: puma.derivatives(*x),
        lambda *x: puma.forward_dynamics_derivatives(*x),
        lambda *x: puma.derivatives(*x, rigid=True),
        lambda *x: puma.forward_dynamics_derivatives(*x, rigid=True),
    ]
    batches = [f(q, qd, qdd) for f in calls]
    bad = qd[3].copy()
    bad[2] = np.nan
    for r in range(12):
        for f, whole in zip(calls, batches):
            one = f(q[r], qd[r], qdd[r])
            assert set(one) == set(whole)
            for k in one:
                assert one[k].shape == whole[k].shape[1:], k
                np.testing.assert_array_equal(one[k], whole[k][r], err_msg=f"{k} row {r}")
            with pytest.raises(ValueError, match="qd") as e:
                f(q[r], bad, qdd[r])
            assert "row" not in str(e.value), "a single state is not named as a row"
