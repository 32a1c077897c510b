#!/usr/bin/env python3
"""Forward dynamics and its exact derivatives at random states of a URDF model, timed.

    PYTHONPATH=build/python python3 examples/dynamics_timing.py [URDF] [--floating-base] [-n N]

Prints the mean time per call of aba, rnea, crba and aba_derivatives (including the Python call
overhead), and checks that RNEA inverts ABA at every state.
"""
import argparse
import pathlib
import time

import numpy as np

import colloco

ROOT = pathlib.Path(__file__).resolve().parents[1]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("urdf", nargs="?", default=str(ROOT / "models/quadruped/quadruped.urdf"))
    parser.add_argument("--floating-base", action="store_true")
    parser.add_argument("-n", type=int, default=2000, help="random states (default 2000)")
    args = parser.parse_args()

    model = colloco.Model.from_urdf(args.urdf, floating_base=args.floating_base)
    data = colloco.Data(model)
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(model.lower_limit), model.lower_limit, -np.pi)
    hi = np.where(np.isfinite(model.upper_limit), model.upper_limit, np.pi)
    q = rng.uniform(lo, hi, (args.n, model.nv))
    v = rng.uniform(-1.0, 1.0, (args.n, model.nv))
    tau = rng.uniform(-1.0, 1.0, (args.n, model.nv))
    print(f"{model.name}: nv = {model.nv}, mass {model.total_mass:.3f} kg, {args.n} random states")

    worst = 0.0
    for k in range(args.n):
        qdd = colloco.aba(model, data, q[k], v[k], tau[k]).copy()
        worst = max(worst, np.max(np.abs(colloco.rnea(model, data, q[k], v[k], qdd) - tau[k])))
    print(f"max |rnea(q, v, aba(q, v, tau)) - tau| = {worst:.2e}")

    calls = {
        "aba": lambda k: colloco.aba(model, data, q[k], v[k], tau[k]),
        "rnea": lambda k: colloco.rnea(model, data, q[k], v[k], tau[k]),
        "crba": lambda k: colloco.crba(model, data, q[k]),
        "aba_derivatives": lambda k: colloco.aba_derivatives(model, data, q[k], v[k], tau[k]),
    }
    for name, call in calls.items():
        start = time.perf_counter()
        for k in range(args.n):
            call(k)
        per_call = (time.perf_counter() - start) / args.n
        print(f"{name:16s} {per_call * 1e6:8.2f} us per call")


if __name__ == "__main__":
    main()
