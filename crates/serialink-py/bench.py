"""Inverse dynamics of N = 10^5 random states, side by side in one process, interleaved:

- ``robot.rnea(Q, QD, QDD)``: the Python method on (N, n) arrays (batch kernels, GIL released),
  a new result array each call;
- ``robot.rnea(Q, QD, QDD, out=TAU)``: the same into a result array allocated once;
- the Rust batch kernel itself on the same arrays (``batch::rnea_with``, timed in Rust: no
  argument conversion, no finite check of the result), into an output buffer whose pages were
  written before the timed call (as an ``out=`` array's are), and into a new buffer per call
  (allocated, zeroed and freed inside the timing, as ``robot.rnea`` without ``out=`` does);
- a Python loop over ``pinocchio.rnea`` (pip ``pin``), one state per call;
- Pinocchio's own batch ``rneaInParallel`` where its bindings expose it (all CPUs).

Run by hand (not in CI):

    pip install pin                # Pinocchio's wheels; only this script uses them
    python crates/serialink-py/bench.py [--states 100000] [--repeats 7] [--inner 8] [--robots puma560 panda]

Each round runs every method, serialink's ``--inner`` times each (alternating), Pinocchio's
once; the minimum over ``--repeats`` rounds is reported, per state. The
Pinocchio model is built from ``robot.to_urdf()`` (the rigid links: URDF has no rotors or
motor-side friction), so every method computes the rigid-link torques ``rnea(..., rigid=True)``;
the script checks that serialink and Pinocchio agree to 1e-9 before timing. Goals (issue 15):
the Python layer's overhead <= 10 % over the Rust kernel, >= 20x faster per state than the
Python loop over Pinocchio; the last lines print each ratio against its goal.
"""

import argparse
import os
import time

import numpy as np

import serialink as sl
from serialink import _serialink


def states(robot, rows, rng):
    lo, hi = robot.qlim[:, 0], robot.qlim[:, 1]
    lo = np.where(np.isfinite(lo), lo, -np.pi)
    hi = np.where(np.isfinite(hi), hi, np.pi)
    q = rng.uniform(lo, hi, (rows, robot.dof))
    return q, rng.uniform(-1, 1, q.shape), rng.uniform(-1, 1, q.shape)


def timed(f):
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def main():
    p = argparse.ArgumentParser(description="serialink vs Pinocchio: RNEA over N states")
    p.add_argument("--states", type=int, default=100_000)
    p.add_argument("--repeats", type=int, default=7, help="rounds (each: every method)")
    p.add_argument("--inner", type=int, default=8, help="serialink calls per method and round")
    p.add_argument("--robots", nargs="+", default=["puma560", "panda"])
    a = p.parse_args()
    try:
        import pinocchio as pin
    except ImportError:
        pin = None
        print("pinocchio not installed (pip install pin): its columns are left out")
    rng = np.random.default_rng(0)
    cpus = len(os.sched_getaffinity(0)) if hasattr(os, "sched_getaffinity") else os.cpu_count()
    print(
        f"N = {a.states} states, {a.repeats} interleaved rounds ({a.inner} serialink calls per method and round),"
        f" minimum; {cpus} CPUs, rigid-link RNEA"
    )
    header = (
        f"{'robot':<9} {'python':>11} {'rust new':>11} {'overhead':>9} {'py out=':>11} {'rust':>11} {'overhead':>9}"
        f" {'pin loop':>11} {'pin batch':>11}"
    )
    print(header)
    print("-" * len(header))
    ratios = []
    for name in a.robots:
        robot = sl.Robot.load(name)
        q, qd, qdd = states(robot, a.states, rng)
        tau = robot.rnea(q, qd, qdd, rigid=True)
        out = np.empty_like(tau)
        model = data = None
        batch_pin = None
        if pin is not None:
            model = pin.buildModelFromXML(robot.to_urdf())
            data = model.createData()
            check = np.array([pin.rnea(model, data, q[i], qd[i], qdd[i]) for i in range(100)])
            err = np.max(np.abs(check - tau[:100])) / (1 + np.max(np.abs(tau[:100])))
            assert err < 1e-9, f"{name}: serialink and Pinocchio disagree ({err:e})"
            if hasattr(pin, "rneaInParallel") and hasattr(pin, "ModelPool"):
                pool = pin.ModelPool(model, cpus)
                qT, vT, aT = (np.asfortranarray(x.T) for x in (q, qd, qdd))
                pout = np.zeros_like(qT, order="F")

                def batch_pin():
                    pin.rneaInParallel(cpus, pool, qT, vT, aT, pout)

        def loop():
            for i in range(len(q)):
                pin.rnea(model, data, q[i], qd[i], qdd[i])

        best = {"py": np.inf, "out": np.inf, "rust": np.inf, "rust_new": np.inf, "loop": np.inf, "pbatch": np.inf}
        for _ in range(a.repeats):
            # serialink's four variants alternate `--inner` times per round (each call takes
            # milliseconds, so the minimum needs more samples than the slow Pinocchio loop)
            for _ in range(a.inner):
                best["py"] = min(best["py"], timed(lambda: robot.rnea(q, qd, qdd, rigid=True)))
                t = _serialink._time_batch_rnea(robot, q, qd, qdd, rigid=True, repeats=1, fresh=True)
                best["rust_new"] = min(best["rust_new"], t[0])
                best["out"] = min(best["out"], timed(lambda: robot.rnea(q, qd, qdd, rigid=True, out=out)))
                t = _serialink._time_batch_rnea(robot, q, qd, qdd, rigid=True, repeats=1)
                best["rust"] = min(best["rust"], t[0])
            if pin is not None:
                best["loop"] = min(best["loop"], timed(loop))
                if batch_pin is not None:
                    best["pbatch"] = min(best["pbatch"], timed(batch_pin))
        assert np.array_equal(out, tau)
        per = {k: v / a.states * 1e9 for k, v in best.items()}  # ns per state
        fmt = lambda x: f"{x:8.1f} ns" if np.isfinite(x) else "        --"
        print(
            f"{name:<9} {fmt(per['py']):>11} {fmt(per['rust_new']):>11} {(best['py'] / best['rust_new'] - 1) * 100:8.1f}%"
            f" {fmt(per['out']):>11} {fmt(per['rust']):>11} {(best['out'] / best['rust'] - 1) * 100:8.1f}%"
            f" {fmt(per['loop']):>11} {fmt(per['pbatch']):>11}"
        )
        ratios.append((name, best))
    print(
        "per state (minimum over the repeats). python: robot.rnea, a new array per call, against rust new:"
        " the kernel into a new buffer per call;\npy out=: robot.rnea(..., out=) against rust: the kernel"
        " into a buffer written before. Every sample is one call, not the second of two back to back"
        " (which would find the pool's threads still awake). overhead = python / rust - 1"
    )
    print()

    def verdict(ok):
        return "met" if ok else "NOT met"

    for name, b in ratios:
        r = b["py"] / b["rust_new"]
        print(
            f"{name}: python / rust batch, new result each call = {r:.3f}"
            f" (overhead {(r - 1) * 100:.1f} %, goal <= 10 %: {verdict(r <= 1.10)})"
        )
        r = b["out"] / b["rust"]
        print(
            f"{name}: python out= / rust batch, written buffer = {r:.3f}"
            f" (overhead {(r - 1) * 100:.1f} %, goal <= 10 %: {verdict(r <= 1.10)})"
        )
        r = b["py"] / b["rust"]
        print(f"{name}: python (new result) / rust batch (written buffer) = {r:.3f}")
        if np.isfinite(b["loop"]):
            r = b["loop"] / b["py"]
            print(f"{name}: pinocchio loop / python = {r:.1f}x (goal >= 20x: {verdict(r >= 20)})")
        if np.isfinite(b["pbatch"]):
            print(f"{name}: pinocchio rneaInParallel / python = {b['pbatch'] / b['py']:.2f}x")


if __name__ == "__main__":
    main()
