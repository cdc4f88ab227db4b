"""A dynamics dataset for learning: N random Panda states (q, qd, qdd, tau_in) -> tau, the
diagonal of M and the forward-dynamics accelerations qdd_fd, computed on a Ray cluster with
serialink.ray.map_batches, and the rate in states per second.

    python crates/serialink-py/examples/ray_dataset.py                     # 10^7 states, in memory
    python crates/serialink-py/examples/ray_dataset.py --states 1000000 --output out/panda_set
    python crates/serialink-py/examples/ray_dataset.py --address auto      # an existing cluster

States are drawn uniformly inside the joint limits (q), in [-2, 2] rad/s (qd), [-5, 5] rad/s^2
(qdd) and [-20, 20] N*m (tau_in), generated and sent in blocks of --block states so the driver
never holds the whole set. With --output each block becomes Parquet files in that folder
(block-XXXX/part-YYYYY.parquet; 10^7 states are about 2.8 GB), readable by Ray Data, Dask,
Spark, pyarrow and serialink.ray.read_parquet.
"""

import argparse
import pathlib
import time

import numpy as np
import ray

import serialink as sl
import serialink.ray as slr


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--states", type=int, default=10_000_000)
    p.add_argument("--block", type=int, default=1_000_000, help="states generated and sent at a time")
    p.add_argument("--chunk", type=int, default=65_536, help="states per Ray task")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--address", default=None, help="Ray cluster address (default: a local one)")
    p.add_argument("--num-cpus", type=int, default=None, help="CPUs of the local cluster")
    p.add_argument("--output", type=pathlib.Path, default=None, help="write a Parquet dataset here")
    a = p.parse_args()

    if a.address is None:
        ray.init(num_cpus=a.num_cpus, include_dashboard=False)
    else:
        ray.init(address=a.address)
    robot = sl.Robot.load("panda")
    n = robot.dof
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    rng = np.random.default_rng(a.seed)
    compute = ["tau", "M_diag", "qdd_fd"]
    done, checksum = 0, 0.0
    t0 = time.perf_counter()
    for b, start in enumerate(range(0, a.states, a.block)):
        rows = min(a.block, a.states - start)
        states = {
            "q": rng.uniform(lo, hi, (rows, n)),
            "qd": rng.uniform(-2, 2, (rows, n)),
            "qdd": rng.uniform(-5, 5, (rows, n)),
            "tau_in": rng.uniform(-20, 20, (rows, n)),
        }
        out = None if a.output is None else a.output / f"block-{b:04d}"
        result = slr.map_batches(robot, states, compute=compute, chunk=a.chunk, output=out)
        if out is None:
            checksum += float(result["tau"].sum())
        done += rows
    elapsed = time.perf_counter() - t0
    cpus = int(ray.cluster_resources().get("CPU", 0))
    print(f"{done} Panda states -> {', '.join(compute)} in {elapsed:.2f} s on {cpus} CPUs: {done / elapsed:,.0f} states/s")
    if a.output is not None:
        print(f"dataset: {a.output}")
    else:
        print(f"sum of tau: {checksum:.6e}")


if __name__ == "__main__":
    main()
