"""The ``out=`` argument of the array methods: filled in place and returned, or ValueError."""

import numpy as np
import pytest

import serialink as sl

RNG = np.random.default_rng(11)
ROWS = 9


@pytest.fixture(scope="module", params=["puma560", "panda"])
def robot(request):
    return sl.Robot.load(request.param)


def calls(robot, q, qd, qdd):
    """(label, bound method, positional arrays, keywords, trailing shape of one state)."""
    n = robot.dof
    return [
        ("fk", robot.fk, (q,), {}, (4, 4)),
        ("jacobian", robot.jacobian, (q,), {}, (6, n)),
        ("rnea", robot.rnea, (q, qd, qdd), {}, (n,)),
        ("rnea_rigid", robot.rnea, (q, qd, qdd), {"rigid": True}, (n,)),
        ("gravity_torques", robot.gravity_torques, (q,), {}, (n,)),
        ("bias", robot.bias, (q, qd), {}, (n,)),
        ("bias_rigid", robot.bias, (q, qd), {"rigid": True}, (n,)),
        ("mass_matrix", robot.mass_matrix, (q,), {}, (n, n)),
        ("mass_matrix_rigid", robot.mass_matrix, (q,), {"rigid": True}, (n, n)),
        ("forward_dynamics", robot.forward_dynamics, (q, qd, qdd), {}, (n,)),
        ("forward_dynamics_rigid", robot.forward_dynamics, (q, qd, qdd), {"rigid": True}, (n,)),
    ]


def states(robot, rows):
    return [RNG.uniform(-1.0, 1.0, (rows, robot.dof)) for _ in range(3)]


@pytest.mark.parametrize("rows", [ROWS, 1, 0, None])
def test_out_is_filled_in_place_and_returned(robot, rows):
    q, qd, qdd = states(robot, 1 if rows is None else rows)
    if rows is None:  # one state, shape (n,)
        q, qd, qdd = q[0], qd[0], qdd[0]
    lead = () if rows is None else (rows,)
    for label, method, args, kw, trailing in calls(robot, q, qd, qdd):
        want = method(*args, **kw)
        out = np.full(lead + trailing, np.nan)
        got = method(*args, **kw, out=out)
        assert got is out, label
        # the same kernel on the same inputs: bit for bit
        assert np.array_equal(out, want), label
        assert method(*args, **kw, out=None).shape == want.shape, label


def test_out_is_reused_across_calls(robot):
    out = np.empty((ROWS, robot.dof))
    for _ in range(3):
        q, qd, qdd = states(robot, ROWS)
        robot.rnea(q, qd, qdd, out=out)
        assert np.array_equal(out, robot.rnea(q, qd, qdd))


def wrong_outs(shape):
    """(what, out) pairs that are not a float64 C-contiguous writeable array of `shape`."""
    bigger = (shape[0] + 1,) + shape[1:]
    readonly = np.zeros(shape)
    readonly.setflags(write=False)
    strided = np.zeros(shape[:-1] + (2 * shape[-1],))[..., ::2]
    assert strided.shape == shape and not strided.flags.c_contiguous
    return [
        ("more rows", np.zeros(bigger)),
        ("one state", np.zeros(shape[1:])),
        ("flat", np.zeros(int(np.prod(shape)))),
        ("float32", np.zeros(shape, dtype=np.float32)),
        ("int64", np.zeros(shape, dtype=np.int64)),
        ("complex", np.zeros(shape, dtype=complex)),
        ("big-endian", np.zeros(shape, dtype=">f8")),
        ("Fortran order", np.zeros(shape, order="F")),
        ("strided view", strided),
        ("read-only", readonly),
        ("list", np.zeros(shape).tolist()),
        ("scalar", 0.0),
    ]


def test_wrong_out_is_a_value_error_and_left_alone(robot):
    q, qd, qdd = states(robot, ROWS)
    for label, method, args, kw, trailing in calls(robot, q, qd, qdd):
        for what, out in wrong_outs((ROWS,) + trailing):
            before = np.array(out, copy=True)
            with pytest.raises(ValueError, match="^out: ") as e:
                method(*args, **kw, out=out)
            if what == "float32":
                assert "float32" in str(e.value) or "<f4" in str(e.value), str(e.value)
            if what == "read-only":
                assert "read-only" in str(e.value)
            if what == "strided view":
                assert "C-contiguous" in str(e.value)
            if what == "more rows":
                assert f"({ROWS + 1}," in str(e.value) and f"({ROWS}," in str(e.value), str(e.value)
            assert np.array_equal(np.asarray(out), before), f"{label}: {what} was written"


def test_out_aliasing_an_input_is_a_value_error(robot):
    n = robot.dof
    q, qd, qdd = states(robot, ROWS)
    want = robot.rnea(q, qd, qdd)
    for k, name in enumerate(("q", "qd", "qdd")):
        args = [q.copy(), qd.copy(), qdd.copy()]
        kept = args[k].copy()
        with pytest.raises(ValueError, match="shares memory with an input"):
            robot.rnea(*args, out=args[k])
        assert np.array_equal(args[k], kept), f"{name} was written"
    # overlapping views of one buffer are refused; disjoint ones are fine
    big = np.zeros((2 * ROWS, n))
    big[:ROWS] = q
    with pytest.raises(ValueError, match="shares memory"):
        robot.rnea(big[:ROWS], qd, qdd, out=big[ROWS // 2 : ROWS // 2 + ROWS])
    got = robot.rnea(big[:ROWS], qd, qdd, out=big[ROWS:])
    assert np.shares_memory(got, big) and np.array_equal(got, want)
    assert np.array_equal(big[:ROWS], q)
    # an input converted on the way in (here: a list) is a copy, so its source may be `out`
    fk = robot.fk(q)
    poses = np.zeros((ROWS, 4, 4))
    assert np.array_equal(robot.fk(q.tolist(), out=poses), fk)


def test_bad_input_with_out_names_the_row(robot):
    q, qd, qdd = states(robot, ROWS)
    q[4, 1] = np.nan
    out = np.zeros((ROWS, robot.dof))
    with pytest.raises(ValueError, match="row 4"):
        robot.rnea(q, qd, qdd, out=out)
    with pytest.raises(ValueError, match="shape"):
        robot.rnea(q[:3], qd, qdd, out=out)


OUT_METHODS = ["fk", "jacobian", "rnea", "gravity_torques", "bias", "mass_matrix", "forward_dynamics"]


def test_out_is_in_the_signatures_stubs_and_docstrings():
    import inspect
    import pathlib
    import re

    stub = (pathlib.Path(sl.__file__).parent / "_serialink.pyi").read_text()
    for m in OUT_METHODS:
        sig = inspect.signature(getattr(sl.Robot, m))
        assert sig.parameters["out"].kind is inspect.Parameter.KEYWORD_ONLY, m
        assert sig.parameters["out"].default is None, m
        d = re.search(rf"def {m}\((.*?)\) -> F64:", stub, re.S)
        assert d and "out: Optional[F64] = None" in d.group(1), f"stub of {m}"
        assert "``out``" in getattr(sl.Robot, m).__doc__, f"docstring of {m}"
