"""Regressions, one test per defect, named after what broke (issue 28: forked workers, memory,
input layouts, the one-state path, Ctrl-C in a simulation, IK tolerances, shapes, equality).

Tests that could hang or abort the interpreter run in a subprocess of their own, in a session
of its own, killed with its children when it outlives its time limit: a regression fails the
test instead of hanging the suite.
"""

import os
import pathlib
import pickle
import signal
import subprocess
import sys
import textwrap

import numpy as np
import pytest

import serialink as sl
from serialink import _serialink

RNG = np.random.default_rng(28)

#: The longest a subprocess of these tests may run (a healthy one takes a few seconds).
LIMIT_S = float(os.environ.get("SERIALINK_TEST_LIMIT_S", "120"))


def run_script(tmp_path, source, *args, env=None):
    """Runs `source` as a Python script in a new session; returns (returncode, output). On
    timeout the whole session (the script and any process it forked) is killed and the test
    fails."""
    script = tmp_path / "script.py"
    script.write_text(textwrap.dedent(source))
    full_env = dict(os.environ)
    full_env.update(env or {})
    p = subprocess.Popen(
        [sys.executable, str(script), *map(str, args)],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        env=full_env,
        cwd=tmp_path,
        start_new_session=True,
    )
    try:
        out, _ = p.communicate(timeout=LIMIT_S)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        out, _ = p.communicate()
        pytest.fail(f"the script did not end within {LIMIT_S} s:\n{out}")
    return p.returncode, out


@pytest.fixture(scope="module")
def puma():
    return sl.Robot.load("puma560")


@pytest.fixture(scope="module")
def panda():
    return sl.Robot.load("panda")


# --- a forked child's batches (item 4) ------------------------------------------------------

FORK = """
    import os, sys
    import numpy as np
    import serialink as sl

    mode = sys.argv[1]
    r = sl.Robot.load("panda")
    Q = np.random.default_rng(0).uniform(-1, 1, (20_000, 7))
    if mode == "own":
        sl.set_num_threads(2)
    want = r.rnea(Q, Q, Q)  # the parent's pool is running now
    want_m = r.mass_matrix(Q)
    want_d = r.derivatives(Q, Q, Q)["dtau_dq"]
    pid = os.fork()
    if pid == 0:
        code = 3
        try:
            ok = np.array_equal(r.rnea(Q, Q, Q), want) and sl.num_threads() == 2
            sl.set_num_threads(1)
            ok = ok and np.array_equal(r.rnea(Q, Q, Q), want) and sl.num_threads() == 1
            sl.set_num_threads(None)
            ok = ok and np.array_equal(r.mass_matrix(Q), want_m)
            ok = ok and np.array_equal(r.derivatives(Q, Q, Q)["dtau_dq"], want_d)
            code = 0 if ok else 4
        finally:
            os._exit(code)
    _, status = os.waitpid(pid, 0)
    # the parent's pool still works
    assert np.array_equal(r.rnea(Q, Q, Q), want)
    sys.exit(os.waitstatus_to_exitcode(status))
"""


@pytest.mark.parametrize("mode", ["default", "own"])
def test_a_forked_child_runs_batches_after_the_parent_did(tmp_path, mode):
    # two threads whatever the machine: a pool of one would run every call on the caller
    code, out = run_script(tmp_path, FORK, mode, env={"RAYON_NUM_THREADS": "2"})
    assert code == 0, out


POOLS = """
    import multiprocessing as mp, sys
    from concurrent.futures import ProcessPoolExecutor
    import numpy as np
    import serialink as sl

    def work(seed):
        r = sl.Robot.load("panda")
        Q = np.random.default_rng(seed).uniform(-1, 1, (20_000, 7))
        return r.rnea(Q, Q, Q)

    if __name__ == "__main__":
        method = sys.argv[1]
        want = [work(s) for s in range(4)]  # the parent's pool is running now
        ctx = mp.get_context(method)
        with ctx.Pool(2) as pool:
            got = pool.map_async(work, range(4)).get(timeout=60)
        with ProcessPoolExecutor(2, mp_context=ctx) as ex:
            got += list(ex.map(work, range(4), timeout=60))
        assert all(np.array_equal(g, w) for g, w in zip(got, want + want))
        print("ok")
"""


@pytest.mark.parametrize("method", ["fork", "spawn", "forkserver"])
def test_multiprocessing_workers_run_batches_under_every_start_method(tmp_path, method):
    code, out = run_script(tmp_path, POOLS, method, env={"RAYON_NUM_THREADS": "2"})
    assert code == 0 and "ok" in out, out


# --- out of memory (item 5) -----------------------------------------------------------------

OOM = """
    import resource, sys
    import numpy as np
    import serialink as sl

    which = sys.argv[1]
    r = sl.Robot.load("panda")
    r.mass_matrix(np.zeros((100_000, 7)))  # the pool's threads started before the limit
    N = 2_000_000
    q = np.zeros((N, 7))  # inputs allocated before the limit (untouched pages)
    targets = np.zeros((N, 4, 4))

    def address_space():
        for line in open("/proc/self/status"):
            if line.startswith("VmSize:"):
                return int(line.split()[1]) * 1024

    # 64 MiB more than now: every result below needs more than that
    limit = address_space() + (64 << 20)
    resource.setrlimit(resource.RLIMIT_AS, (limit, resource.getrlimit(resource.RLIMIT_AS)[1]))
    calls = {
        "mass_matrix": lambda: r.mass_matrix(q),
        "rnea": lambda: r.rnea(q, q, q),
        "derivatives": lambda: r.derivatives(q, q, q),
        "forward_dynamics_derivatives": lambda: r.forward_dynamics_derivatives(q, q, q),
        "ik": lambda: r.ik(targets),
        "broadcast": lambda: r.rnea(q, q[0], q[0]),
    }
    try:
        calls[which]()
    except MemoryError as e:
        print("MemoryError:", e)
        r.rnea(q[:10], q[:10], q[:10])  # the interpreter and the extension go on
        sys.exit(0)
    sys.exit(2)
"""


@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="RLIMIT_AS and /proc are Linux's")
@pytest.mark.parametrize(
    "which", ["mass_matrix", "rnea", "derivatives", "forward_dynamics_derivatives", "ik", "broadcast"]
)
def test_a_result_too_large_for_the_memory_is_a_memory_error(tmp_path, which):
    code, out = run_script(tmp_path, OOM, which)
    assert code == 0 and "MemoryError: cannot allocate" in out, out


# --- input layouts (item 10) ----------------------------------------------------------------


def unaligned(a):
    """A copy of `a` (float64) whose data starts one byte past an aligned address."""
    a = np.ascontiguousarray(a, dtype=np.float64)
    u = np.frombuffer(b"\0" + a.tobytes(), np.float64, offset=1).reshape(a.shape)
    assert not u.flags.aligned
    return u


def readonly(a):
    a = a.copy()
    a.setflags(write=False)
    return a


LAYOUTS = {
    "unaligned": unaligned,
    "byte_swapped": lambda a: a.astype(">f8"),
    "readonly": readonly,
    "strided": lambda a: np.repeat(a, 2, axis=-1)[..., ::2],
    "fortran": np.asfortranarray,
    "float32_exact": lambda a: a.astype(np.float32).astype(np.float64).astype(np.float32),
    "list": lambda a: a.tolist(),
    "negative_strides": lambda a: np.ascontiguousarray(a[..., ::-1])[..., ::-1],
    "unaligned_byte_swapped": lambda a: np.frombuffer(b"\0" + a.astype(">f8").tobytes(), ">f8", offset=1).reshape(a.shape),
}


@pytest.mark.parametrize("layout", list(LAYOUTS))
@pytest.mark.parametrize("rows", [None, 5], ids=["one", "batch"])
def test_every_input_layout_gives_the_plain_arrays_result(puma, layout, rows):
    shape = (6,) if rows is None else (rows, 6)
    q, qd, qdd = (np.float32(RNG.uniform(-1, 1, shape)).astype(np.float64) for _ in range(3))
    make = LAYOUTS[layout]
    calls = [
        lambda a, b, c: puma.fk(a),
        lambda a, b, c: puma.jacobian(a),
        lambda a, b, c: puma.rnea(a, b, c),
        lambda a, b, c: puma.gravity_torques(a),
        lambda a, b, c: puma.bias(a, b),
        lambda a, b, c: puma.mass_matrix(a),
        lambda a, b, c: puma.forward_dynamics(a, b, c),
        lambda a, b, c: puma.derivatives(a, b, c)["dtau_dq"],
        lambda a, b, c: puma.forward_dynamics_derivatives(a, b, c)["dqdd_dq"],
    ]
    for call in calls:
        np.testing.assert_array_equal(call(make(q), make(qd), make(qdd)), call(q, qd, qdd))
    targets = puma.fk(q)
    # float32 keeps q's values (float32 numbers) but not those of the poses
    make_t = (lambda a: a) if layout == "float32_exact" else make
    np.testing.assert_array_equal(puma.ik(make_t(targets), make(q))[0], puma.ik(targets, q)[0])
    if rows is None:
        got = puma.simulate(make(q), make(qd), duration=0.01, tau=make(qdd))["q"]
        np.testing.assert_array_equal(got, puma.simulate(q, qd, duration=0.01, tau=qdd)["q"])


def test_an_unaligned_input_is_no_panic(puma):
    q = np.frombuffer(b"\0" + np.zeros(6).tobytes(), np.float64, offset=1)
    np.testing.assert_array_equal(puma.rnea(q, q, q), puma.rnea(np.zeros(6), np.zeros(6), np.zeros(6)))


def test_an_unaligned_out_is_a_value_error(puma):
    buf = np.frombuffer(bytearray(6 * 8 + 1), np.float64, offset=1)
    assert buf.flags.writeable and not buf.flags.aligned
    with pytest.raises(ValueError, match="out: .*not aligned"):
        puma.rnea(np.zeros(6), np.zeros(6), np.zeros(6), out=buf)


# --- the one-state path (item 11) -----------------------------------------------------------


@pytest.mark.parametrize("threads", [1, 2, None])
def test_a_one_state_call_never_enters_a_thread_pool(puma, threads):
    q = np.full(6, 0.1)
    target = puma.fk(q)
    out = np.empty(6)
    sl.set_num_threads(threads)
    try:
        before = _serialink._pool_entries()
        puma.fk(q)
        puma.jacobian(q)
        puma.rnea(q, q, q)
        puma.rnea(q, q, q, rigid=True, out=out)
        puma.gravity_torques(q)
        puma.bias(q, q)
        puma.mass_matrix(q)
        puma.forward_dynamics(q, q, q)
        puma.forward_dynamics(q, q, q, rigid=True)
        puma.derivatives(q, q, q)
        puma.forward_dynamics_derivatives(q, q, q)
        puma.ik(target, q)
        assert _serialink._pool_entries() == before
        # a batch does (the counter counts)
        puma.rnea(q[None], q[None], q[None])
        assert _serialink._pool_entries() > before
    finally:
        sl.set_num_threads(None)


# --- Ctrl-C in a simulation (item 12) -------------------------------------------------------

SIGINT = """
    import os, signal, sys, threading
    import numpy as np
    import serialink as sl

    r = sl.Robot.load("pendulum1")
    try:
        threading.Timer(0.2, os.kill, (os.getpid(), signal.SIGINT)).start()
        # 10⁹ steps: hours, were Ctrl-C not looked for while it runs
        r.simulate(np.array([0.5]), duration=1e5, dt=1e-4, record_every=10**6)
    except KeyboardInterrupt:
        print("KeyboardInterrupt")
        sys.exit(0)
    sys.exit(2)
"""


def test_ctrl_c_stops_a_long_simulation(tmp_path):
    code, out = run_script(tmp_path, SIGINT)
    assert code == 0 and "KeyboardInterrupt" in out, out


# --- IK tolerances (item 13) ----------------------------------------------------------------


def test_ik_reports_the_tolerance_it_converged_to_and_defaults_to_precise(panda):
    q = RNG.uniform(-1, 1, (3, 7))
    default = panda.ik(panda.fk(q), np.zeros(7))
    assert default.preset == "precise"
    assert default.tolerance == {"position": 1e-9, "orientation": 1e-9}
    assert panda.ik(panda.fk(q), preset="fast").tolerance == {"position": 1e-6, "orientation": 1e-6}
    seed = panda.ik(panda.fk(q), preset="seed")
    assert seed.preset == "seed" and seed.tolerance == {"error_norm": 0.5}
    # still unpacks as (q, converged, error)
    qs, ok, err = seed
    assert qs.shape == (3, 7) and ok.shape == (3,) and err.shape == (3,)
    assert len(seed) == 3 and seed[0] is seed.q and seed[-1] is seed.error
    assert "tolerance" in sl.Robot.ik.__doc__ and "0.5" in sl.Robot.ik.__doc__
    # it crosses processes as a tuple did
    back = pickle.loads(pickle.dumps(seed))
    assert back.preset == "seed" and back.tolerance == seed.tolerance
    for a, b in zip(back, seed):
        np.testing.assert_array_equal(a, b)


# --- shapes, arguments, equality, messages (items 20, 29) -----------------------------------


def test_a_scalar_q_is_reported_as_shape_scalar(puma):
    with pytest.raises(ValueError, match=r"shape \(\) does not fit"):
        puma.fk(0.0)


@pytest.mark.parametrize("bad", [True, False, 2.0, "2"])
def test_set_num_threads_refuses_what_is_not_an_integer(bad):
    with pytest.raises(TypeError, match="n: expected an integer"):
        sl.set_num_threads(bad)
    sl.set_num_threads(np.int64(2))
    try:
        assert sl.num_threads() == 2
    finally:
        sl.set_num_threads(None)


def test_a_state_vector_broadcasts_against_a_batch(puma):
    Q = RNG.uniform(-1, 1, (5, 6))
    v, w = RNG.uniform(-1, 1, 6), RNG.uniform(-1, 1, 6)
    tile = lambda x: np.tile(x, (5, 1))  # noqa: E731
    np.testing.assert_array_equal(puma.rnea(Q, v, w), puma.rnea(Q, tile(v), tile(w)))
    np.testing.assert_array_equal(puma.rnea(v, Q, w[None]), puma.rnea(tile(v), Q, tile(w)))
    np.testing.assert_array_equal(puma.bias(v, Q), puma.bias(tile(v), Q))
    np.testing.assert_array_equal(puma.forward_dynamics(Q, v, w), puma.forward_dynamics(Q, tile(v), tile(w)))
    got = puma.derivatives(Q, v, w)
    want = puma.derivatives(Q, tile(v), tile(w))
    for k in want:
        np.testing.assert_array_equal(got[k], want[k], err_msg=k)
    # one state in (1, n) form keeps its leading dimension, as numpy's result would
    assert puma.rnea(v[None], w, w).shape == (1, 6)
    # one target, several starts: a solve per start
    targets = puma.fk(Q)
    q, ok, err = puma.ik(targets[0], Q)
    assert q.shape == (5, 6) and ok.shape == (5,)
    np.testing.assert_array_equal(q, puma.ik(np.stack([targets[0]] * 5), Q)[0])
    with pytest.raises(ValueError, match="same number of states"):
        puma.rnea(Q, Q[:3], Q)


def test_robots_are_equal_by_value_and_hash_alike():
    a, b = sl.Robot.load("panda"), sl.Robot.load("panda")
    assert a is not b and a == b and not (a != b) and hash(a) == hash(b)
    assert len({a, b}) == 1
    c = pickle.loads(pickle.dumps(a))
    assert c == a and hash(c) == hash(a)
    assert a != sl.Robot.load("puma560")
    assert a != "panda" and a != None  # noqa: E711


def test_a_missing_robot_file_is_named_once(tmp_path):
    path = str(tmp_path / "nonexistent.toml")
    with pytest.raises(sl.ModelError) as e:
        sl.Robot.load(path)
    assert str(e.value).count("nonexistent.toml") == 1, str(e.value)


def test_to_toml_writes_each_number_in_its_shortest_form():
    # the TOML text is dh-model's writer's (`RobotSpec::to_toml_string`)
    from conftest import URDF

    import re

    robot = sl.Robot.load(str(URDF / "ur5.urdf"), tip="tool0")
    text = robot.to_toml()
    numbers = re.findall(r"(?<![\w.])-?\d+\.\d+(?:[eE][-+]?\d+)?", text)
    assert numbers
    long = [x for x in numbers if len(x) > len(repr(float(x)))]
    assert not long, long[:5]
    assert sl.Robot.from_toml(text) == robot


def test_a_urdf_without_its_extension_takes_tip_like_the_command_line(tmp_path):
    # dh-model reads a file with no extension by its content; Robot.load judged URDFs by the
    # `.urdf` extension alone, so `tip=` was refused for one (issue 28, item 23)
    from conftest import URDF

    arm = tmp_path / "ur5"
    arm.write_text("\ufeff\n  " + (URDF / "ur5.urdf").read_text())
    robot = sl.Robot.load(str(arm), tip="tool0")
    assert robot == sl.Robot.load(str(URDF / "ur5.urdf"), tip="tool0")
    toml = tmp_path / "two"
    toml.write_text(sl.Robot.load("planar3").to_toml())
    with pytest.raises(ValueError, match="URDF files only"):
        sl.Robot.load(str(toml), tip="b")
