"""Spread a batch of states over a Ray cluster: ``serialink.ray.map_batches``.

Needs ``ray`` (and ``pyarrow`` for Parquet): ``pip install "serialink[ray]"``. Importing
``serialink`` itself never imports Ray.

>>> import numpy as np, serialink as sl, serialink.ray as slr
>>> robot = sl.Robot.load("panda")
>>> Q = np.zeros((10_000, 7))
>>> out = slr.map_batches(robot, {"q": Q, "qd": Q, "qdd": Q}, compute=["tau", "M"])  # doctest: +SKIP
>>> out["tau"].shape, out["M"].shape  # doctest: +SKIP
((10000, 7), (10000, 7, 7))

The states are cut into chunks of ``chunk`` rows; each chunk is one Ray task that rebuilds the
robot from its TOML text (a robot crosses process boundaries as text) and runs the batch
kernels on it, on as many threads as the task reserved CPUs (``num_cpus``, default 1). The input arrays go into Ray's object store once and every task reads its rows
from there without a copy. Results come back in row order, or are written as a Parquet
dataset (one file per chunk, ``part-00000.parquet`` …) that Ray Data, Dask, Spark and pyarrow
read back (``read_parquet`` restores the shapes). A bad row fails the call with a
``ValueError`` that names the row's index in the whole input.
"""

from __future__ import annotations

import os
import pathlib
import re
from typing import Any, Dict, Iterable, List, Mapping, Optional, Sequence, Tuple, Union, cast

import numpy as np

try:
    import ray
except ImportError as e:  # pragma: no cover - exercised only without ray
    raise ImportError("serialink.ray needs Ray: pip install ray (or pip install 'serialink[ray]')") from e

from ._serialink import Robot, num_threads, set_num_threads

#: Rows per task unless ``map_batches`` is told otherwise: a task costs Ray tens of
#: milliseconds, which tasks of 4096 rows spent over and over (1.0e6 Panda states of ``tau``
#: and ``M`` on a local cluster of two CPUs took about 2.5x as long as in tasks of 16,384 rows or
#: more, which all took the same time); fewer rows per task spread a small batch over more
#: CPUs.
DEFAULT_CHUNK = 65536

#: Input keys (N, n) arrays may have.
INPUTS = ("q", "qd", "qdd", "tau_in")

#: What ``compute`` may name: the inputs each needs and the per-state shape (n = robot.dof).
QUANTITIES = {
    "tau": (("q", "qd", "qdd"), lambda n: (n,)),
    "tau_rigid": (("q", "qd", "qdd"), lambda n: (n,)),
    "M": (("q",), lambda n: (n, n)),
    "M_diag": (("q",), lambda n: (n,)),
    "g": (("q",), lambda n: (n,)),
    "bias": (("q", "qd"), lambda n: (n,)),
    "qdd_fd": (("q", "qd", "tau_in"), lambda n: (n,)),
    "T": (("q",), lambda n: (4, 4)),
    "J": (("q",), lambda n: (6, n)),
    # analytic derivatives of the full model (Robot.derivatives, Robot.forward_dynamics_derivatives)
    "dtau_dq": (("q", "qd", "qdd"), lambda n: (n, n)),
    "dtau_dqd": (("q", "qd", "qdd"), lambda n: (n, n)),
    "dqdd_dq": (("q", "qd", "tau_in"), lambda n: (n, n)),
    "dqdd_dqd": (("q", "qd", "tau_in"), lambda n: (n, n)),
    "dqdd_dtau": (("q", "qd", "tau_in"), lambda n: (n, n)),
}

#: The derivative quantities, each computed by one call for all of its kind.
_INVERSE_DERIVATIVES = ("dtau_dq", "dtau_dqd")
_FORWARD_DERIVATIVES = ("dqdd_dq", "dqdd_dqd", "dqdd_dtau")

_SHAPE_KEY = b"serialink.shapes"
_ROW = re.compile(r"row (\d+)")


def _evaluate(robot: Robot, states: Mapping[str, np.ndarray], compute: Sequence[str]) -> Dict[str, np.ndarray]:
    """The quantities ``compute`` of ``states`` (a dict of (N, n) arrays) in this process."""
    out: Dict[str, np.ndarray] = {}
    if any(name in _INVERSE_DERIVATIVES for name in compute):
        inv = cast(Mapping[str, np.ndarray], robot.derivatives(states["q"], states["qd"], states["qdd"]))
        out.update((name, inv[name]) for name in _INVERSE_DERIVATIVES if name in compute)
    if any(name in _FORWARD_DERIVATIVES for name in compute):
        fwd = cast(
            Mapping[str, np.ndarray],
            robot.forward_dynamics_derivatives(states["q"], states["qd"], states["tau_in"]),
        )
        out.update((name, fwd[name]) for name in _FORWARD_DERIVATIVES if name in compute)
    for name in compute:
        if name == "tau":
            out[name] = robot.rnea(states["q"], states["qd"], states["qdd"])
        elif name == "tau_rigid":
            out[name] = robot.rnea(states["q"], states["qd"], states["qdd"], rigid=True)
        elif name == "M":
            out[name] = robot.mass_matrix(states["q"])
        elif name == "M_diag":
            out[name] = np.ascontiguousarray(np.diagonal(robot.mass_matrix(states["q"]), axis1=1, axis2=2))
        elif name == "g":
            out[name] = robot.gravity_torques(states["q"])
        elif name == "bias":
            out[name] = robot.bias(states["q"], states["qd"])
        elif name == "qdd_fd":
            out[name] = robot.forward_dynamics(states["q"], states["qd"], states["tau_in"])
        elif name == "T":
            out[name] = robot.fk(states["q"])
        elif name == "J":
            out[name] = robot.jacobian(states["q"])
    return out


def _shift_rows(message: str, offset: int) -> str:
    """``message`` with every "row k" counted from the start of the whole input."""
    return _ROW.sub(lambda m: f"row {int(m.group(1)) + offset}", message)


_ROBOTS: Dict[str, Robot] = {}


def _robot(text: str) -> Robot:
    """The robot of a TOML text, built once per worker process."""
    r = _ROBOTS.get(text)
    if r is None:
        r = _ROBOTS.setdefault(text, Robot.from_toml(text))
    return r


def _to_table(columns: Mapping[str, np.ndarray]) -> Any:
    """A pyarrow table with one fixed-size-list column per (N, …) array, shapes in the metadata."""
    import json

    import pyarrow as pa

    arrays: List[Any] = []
    names: List[str] = []
    shapes: Dict[str, List[int]] = {}
    for name, a in columns.items():
        a = np.ascontiguousarray(a, dtype=np.float64)
        width = int(np.prod(a.shape[1:], dtype=np.int64))
        flat = pa.array(a.reshape(-1), type=pa.float64())
        arrays.append(pa.FixedSizeListArray.from_arrays(flat, width))
        names.append(name)
        shapes[name] = list(a.shape[1:])
    schema = pa.schema([pa.field(n, arr.type) for n, arr in zip(names, arrays)], metadata={_SHAPE_KEY: json.dumps(shapes)})
    return pa.Table.from_arrays(arrays, schema=schema)


def _from_table(table: Any) -> Dict[str, np.ndarray]:
    """The arrays of a table written by ``_to_table`` (or any table of fixed-size-list columns)."""
    import json

    import pyarrow as pa

    meta = table.schema.metadata or {}
    shapes = json.loads(meta.get(_SHAPE_KEY, b"{}"))
    out: Dict[str, np.ndarray] = {}
    for name in table.column_names:
        col = table.column(name).combine_chunks()
        if not pa.types.is_fixed_size_list(col.type):
            raise ValueError(f"column `{name}`: expected a fixed-size list of float64 per row, got {col.type}")
        width = col.type.list_size
        flat = col.flatten().to_numpy(zero_copy_only=False).astype(np.float64, copy=False)
        shape = tuple(shapes.get(name, [width]))
        out[name] = flat.reshape((len(col),) + shape)
    return out


def read_parquet(path: Union[str, "os.PathLike[str]"]) -> Dict[str, np.ndarray]:
    """A Parquet dataset (a folder of files or one file) written by ``map_batches`` as a dict of
    arrays of their original shapes, rows in order."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    p = pathlib.Path(path)
    files = sorted(p.glob("*.parquet")) if p.is_dir() else [p]
    if not files:
        raise ValueError(f"{p}: no Parquet files")
    tables = [pq.read_table(f) for f in files]
    return _from_table(pa.concat_tables(tables))


def _use_assigned_cpus() -> int:
    """Runs this worker's batch calls on as many threads as the task was granted CPUs (at
    least one), not one per core of the node: Ray runs a task per CPU side by side, and each
    on every core would oversubscribe the node. Returns the thread count."""
    cpus = ray.get_runtime_context().get_assigned_resources().get("CPU", 1.0)
    k = max(1, int(cpus))
    if num_threads() != k:
        set_num_threads(k)
    return k


@ray.remote
def _threads_of_a_task() -> int:
    """The threads a task's batch calls run on (tests)."""
    _use_assigned_cpus()
    return num_threads()


@ray.remote
def _run_task(
    text: str,
    source: Tuple[Any, ...],
    compute: Sequence[str],
    keep: Sequence[str],
    out_file: Optional[str],
) -> Union[Dict[str, np.ndarray], int]:
    """One task's rows: `source` is ("rows", refs, start, stop), rows start..stop of the
    arrays put in Ray's object store, or ("file", path, offset), a Parquet file whose first
    row is row `offset` of the whole input; as `_compute_rows`."""
    _use_assigned_cpus()
    robot = _robot(text)
    if source[0] == "file":
        import pyarrow.parquet as pq

        _, path, offset = source
        states, where = _from_table(pq.read_table(path)), f"{path}: "
    else:
        # refs nested in a tuple are not resolved by Ray: get them here (zero-copy, read-only)
        _, refs, offset, stop = source
        states, where = {k: ray.get(v)[offset:stop] for k, v in refs.items()}, ""
    return _compute_rows(robot, states, compute, keep, out_file, where, offset)


def _compute_rows(
    robot: Robot,
    states: Mapping[str, np.ndarray],
    compute: Sequence[str],
    keep: Sequence[str],
    out_file: Optional[str],
    where: str,
    offset: int,
) -> Union[Dict[str, np.ndarray], int]:
    """`compute` at `states` (a task's rows, the first of them row `offset` of the whole
    input): the results, or, with `out_file`, the number of rows written there as a Parquet
    file with the inputs `keep` beside the results. A bad row's ValueError names its row in
    the whole input, after `where`."""
    try:
        result = _evaluate(robot, states, compute)
    except ValueError as e:
        raise ValueError(where + _shift_rows(str(e), offset)) from None
    if out_file is None:
        return result
    import pyarrow.parquet as pq

    columns = {k: states[k] for k in keep if k in states}
    columns.update(result)
    pq.write_table(_to_table(columns), out_file)
    return len(next(iter(states.values())))


def _check_compute(compute: Iterable[str], available: Iterable[str]) -> List[str]:
    names = list(compute)
    if not names:
        raise ValueError("compute names no quantity")
    have = set(available)
    for name in names:
        if name not in QUANTITIES:
            raise ValueError(f"compute: unknown quantity `{name}` (known: {', '.join(QUANTITIES)})")
        missing = [k for k in QUANTITIES[name][0] if k not in have]
        if missing:
            raise ValueError(f"compute: `{name}` needs the input(s) {', '.join(missing)}")
    return names


def _gather(refs: List[Any]) -> List[Any]:
    """ray.get with the task's own ValueError (its message names the row) re-raised here."""
    try:
        return ray.get(refs)
    except ray.exceptions.RayTaskError as e:
        cause = getattr(e, "cause", None)
        if isinstance(cause, ValueError):
            raise ValueError(str(cause)) from None
        raise


def map_batches(
    robot: Robot,
    states: Union[Mapping[str, np.ndarray], str, "os.PathLike[str]"],
    compute: Sequence[str] = ("tau",),
    chunk: int = DEFAULT_CHUNK,
    address: Optional[str] = None,
    output: Union[str, "os.PathLike[str]", None] = None,
    num_cpus: int = 1,
) -> Union[Dict[str, np.ndarray], pathlib.Path]:
    """Computes ``compute`` for every state on a Ray cluster.

    ``states``: a dict of (N, n) arrays with keys among ``q``, ``qd``, ``qdd``, ``tau_in`` (rad,
    rad/s, rad/s², N·m), or the path of a Parquet dataset with such columns (fixed-size lists of
    float64, as ``map_batches`` writes them; one task per file). ``compute``: names of
    ``QUANTITIES`` (``tau``, ``tau_rigid``, ``M``, ``M_diag``, ``g``, ``bias``, ``qdd_fd``,
    ``T``, ``J``, and the full model's derivatives ``dtau_dq``, ``dtau_dqd`` (from q, qd, qdd),
    ``dqdd_dq``, ``dqdd_dqd``, ``dqdd_dtau`` (from q, qd, tau_in), each (N, n, n)). ``chunk``: rows per task (default 65,536). ``address``: the cluster to join when Ray is not
    initialised yet (``None``: a local one, or ``RAY_ADDRESS``). ``num_cpus``: the CPUs each
    task reserves and the threads its batch calls run on (default 1: Ray runs one task per
    CPU, each on one thread, so a node is never oversubscribed).

    Returns a dict of arrays (N, …) in row order, or, with ``output`` (a folder that must not
    exist or be empty), writes the inputs and results there as a Parquet dataset and returns
    its path. Raises ``ValueError`` naming the row (counted over the whole input) for bad input.
    """
    if not isinstance(robot, Robot):
        raise TypeError("robot: expected a serialink.Robot")
    if not (isinstance(chunk, int) and not isinstance(chunk, bool) and chunk >= 1):
        raise ValueError(f"chunk: expected an integer ≥ 1, got {chunk!r}")
    if not (isinstance(num_cpus, int) and not isinstance(num_cpus, bool) and num_cpus >= 1):
        raise ValueError(f"num_cpus: expected an integer ≥ 1, got {num_cpus!r}")
    out_dir = None
    if output is not None:
        out_dir = pathlib.Path(output)
        if out_dir.exists() and (not out_dir.is_dir() or any(out_dir.iterdir())):
            raise ValueError(f"output: {out_dir} exists and is not an empty folder")
        out_dir.mkdir(parents=True, exist_ok=True)
    if not ray.is_initialized():
        ray.init(address=address)
    text = robot.to_toml()

    def part(i: int) -> Optional[str]:
        """Where task i writes its rows, with `output`."""
        return None if out_dir is None else str(out_dir / f"part-{i:05d}.parquet")

    if isinstance(states, (str, os.PathLike)):
        import pyarrow.parquet as pq

        src = pathlib.Path(states)
        files = sorted(src.glob("*.parquet")) if src.is_dir() else [src]
        if not files:
            raise ValueError(f"{src}: no Parquet files")
        names = pq.read_schema(files[0]).names
        compute = _check_compute(compute, names)
        keep = [k for k in INPUTS if k in names]
        offsets, total = [], 0
        for f in files:
            offsets.append(total)
            total += pq.ParquetFile(f).metadata.num_rows
        refs = [
            _run_task.options(num_cpus=num_cpus).remote(text, ("file", str(f), off), compute, keep, part(i))
            for i, (f, off) in enumerate(zip(files, offsets))
        ]
    else:
        n = robot.dof
        arrays = {}
        for k, v in states.items():
            if k not in INPUTS:
                raise ValueError(f"states: unknown key `{k}` (expected {', '.join(INPUTS)})")
            a = np.ascontiguousarray(v, dtype=np.float64)
            if a.ndim != 2 or a.shape[1] != n:
                raise ValueError(f"states[{k!r}]: shape {a.shape}, expected (N, {n})")
            arrays[k] = a
        if not arrays:
            raise ValueError("states holds no array")
        rows = {a.shape[0] for a in arrays.values()}
        if len(rows) != 1:
            raise ValueError(f"states: the arrays hold different numbers of rows {sorted(rows)}")
        total = rows.pop()
        compute = _check_compute(compute, arrays)
        keep = list(arrays)
        put = {k: ray.put(v) for k, v in arrays.items()}
        bounds = [(s, min(s + chunk, total)) for s in range(0, total, chunk)]
        refs = [
            _run_task.options(num_cpus=num_cpus).remote(text, ("rows", put, s, e), compute, keep, part(i))
            for i, (s, e) in enumerate(bounds)
        ]

    parts = _gather(refs)
    if out_dir is not None:
        return out_dir
    n = robot.dof
    if not parts:
        return {name: np.zeros((0,) + QUANTITIES[name][1](n)) for name in compute}
    return {name: np.concatenate([p[name] for p in parts]) for name in compute}
