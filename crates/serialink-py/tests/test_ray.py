"""serialink.ray on a local Ray cluster of two CPUs (marked `ray`: `pytest -m ray`)."""

import numpy as np
import pytest

import serialink as sl

pytestmark = pytest.mark.ray

ray = pytest.importorskip("ray")
slr = pytest.importorskip("serialink.ray")


@pytest.fixture(scope="module", autouse=True)
def cluster():
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield
    ray.shutdown()


@pytest.fixture(scope="module")
def panda_states():
    robot = sl.Robot.load("panda")
    rng = np.random.default_rng(3)
    n = robot.dof
    rows = 5003  # not a multiple of the chunk
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    states = {
        "q": rng.uniform(lo, hi, (rows, n)),
        "qd": rng.uniform(-1, 1, (rows, n)),
        "qdd": rng.uniform(-1, 1, (rows, n)),
        "tau_in": rng.uniform(-5, 5, (rows, n)),
    }
    return robot, states


def single_process(robot, s):
    return {
        "tau": robot.rnea(s["q"], s["qd"], s["qdd"]),
        "M": robot.mass_matrix(s["q"]),
        "M_diag": np.diagonal(robot.mass_matrix(s["q"]), axis1=1, axis2=2),
        "qdd_fd": robot.forward_dynamics(s["q"], s["qd"], s["tau_in"]),
        "T": robot.fk(s["q"]),
    }


def test_distributed_equals_single_process_exactly(panda_states):
    robot, states = panda_states
    want = single_process(robot, states)
    got = slr.map_batches(robot, states, compute=list(want), chunk=1000)
    assert set(got) == set(want)
    for k in want:
        assert got[k].shape == want[k].shape, k
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)


def test_derivatives_are_distributed_as_single_process(panda_states):
    robot, states = panda_states
    inv = robot.derivatives(states["q"], states["qd"], states["qdd"])
    fwd = robot.forward_dynamics_derivatives(states["q"], states["qd"], states["tau_in"])
    tau = robot.rnea(states["q"], states["qd"], states["qdd"])  # the lane kernel's, not the derivatives' τ
    want = {"dtau_dq": inv["dtau_dq"], "dqdd_dtau": fwd["dqdd_dtau"], "dqdd_dq": fwd["dqdd_dq"], "tau": tau}
    got = slr.map_batches(robot, states, compute=list(want), chunk=2000)
    assert set(got) == set(want)
    for k in want:
        assert got[k].shape == want[k].shape == (len(states["q"]),) + ((7,) if k == "tau" else (7, 7)), k
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)
    with pytest.raises(ValueError, match="tau_in"):
        slr.map_batches(robot, {k: states[k] for k in ("q", "qd", "qdd")}, compute=["dqdd_dqd"])


def test_a_bad_row_fails_with_its_index(panda_states):
    robot, states = panda_states
    bad = {k: v.copy() for k, v in states.items()}
    bad["qd"][3456, 2] = np.nan
    with pytest.raises(ValueError, match=r"row 3456: `qd\[2\]` is not finite"):
        slr.map_batches(robot, bad, compute=["tau"], chunk=1000)


def test_bad_arguments(panda_states):
    robot, states = panda_states
    with pytest.raises(ValueError, match="needs the input"):
        slr.map_batches(robot, {"q": states["q"]}, compute=["tau"])
    with pytest.raises(ValueError, match="unknown quantity"):
        slr.map_batches(robot, states, compute=["energy"])
    with pytest.raises(ValueError, match="shape"):
        slr.map_batches(robot, {"q": states["q"][:, :3]}, compute=["M"])
    with pytest.raises(ValueError, match="different numbers of rows"):
        slr.map_batches(robot, {"q": states["q"], "qd": states["qd"][:10]}, compute=["g"])


def test_parquet_output_round_trips(panda_states, tmp_path):
    import pyarrow.dataset as ds

    robot, states = panda_states
    want = single_process(robot, states)
    out = slr.map_batches(robot, states, compute=["tau", "M", "qdd_fd"], chunk=2000, output=tmp_path / "set")
    assert sorted(p.name for p in out.iterdir()) == ["part-00000.parquet", "part-00001.parquet", "part-00002.parquet"]
    # any Parquet reader sees one row per state with the inputs and the results
    table = ds.dataset(str(out), format="parquet").to_table()
    assert table.num_rows == len(states["q"])
    assert set(table.column_names) == {"q", "qd", "qdd", "tau_in", "tau", "M", "qdd_fd"}
    back = slr.read_parquet(out)
    for k in ("tau", "M", "qdd_fd"):
        np.testing.assert_array_equal(back[k], want[k], err_msg=k)
    for k, v in states.items():
        np.testing.assert_array_equal(back[k], v, err_msg=k)
    # the dataset as input: one task per file, results in order
    again = slr.map_batches(robot, out, compute=["tau", "T"])
    np.testing.assert_array_equal(again["tau"], want["tau"])
    np.testing.assert_array_equal(again["T"], want["T"])
    with pytest.raises(ValueError, match="not an empty folder"):
        slr.map_batches(robot, states, compute=["tau"], output=out)


def test_a_robot_travels_as_text():
    robot = sl.Robot.load("puma560")
    q = np.random.default_rng(1).uniform(-1, 1, (10, 6))
    back = ray.get(ray.put(robot))
    np.testing.assert_array_equal(back.fk(q), robot.fk(q))


def test_a_task_runs_on_the_cpus_it_reserved(panda_states):
    # a Ray worker would otherwise start one thread per core of the node for every task
    assert ray.get(slr._threads_of_a_task.remote()) == 1
    assert ray.get(slr._threads_of_a_task.options(num_cpus=2).remote()) == 2
    robot, states = panda_states
    want = single_process(robot, states)
    got = slr.map_batches(robot, states, compute=["tau", "T"], chunk=2000, num_cpus=2)
    for k in ("tau", "T"):
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)
    for bad in (0, 1.5, True):
        with pytest.raises(ValueError, match="num_cpus"):
            slr.map_batches(robot, states, compute=["tau"], num_cpus=bad)


def test_the_default_chunk_is_large_enough_to_pay_for_a_task():
    import inspect

    assert inspect.signature(slr.map_batches).parameters["chunk"].default == slr.DEFAULT_CHUNK == 65536
    robot = sl.Robot.load("puma560")
    with pytest.raises(ValueError, match="chunk"):
        slr.map_batches(robot, {"q": np.zeros((3, 6))}, compute=["g"], chunk=True)
