#!/usr/bin/env python3
"""Cost of transport of the quadruped trot (scenarios/trot.yaml) over forward speed.

    PYTHONPATH=build/python python3 examples/trot_speed_sweep.py [--speeds 0.05 0.1 0.15] [--out DIR]

The trot optimizes one half cycle and closes the gait with a mirror linkage that shifts base_x by
half a stride; the speed is that shift over the half cycle's duration, so each speed is the
scenario with another shift. For each speed the script solves, replays in MuJoCo, and computes
the planned cost of transport CoT = E / (m g d): E the positive mechanical work of the joint
torques over the half cycle (trapezoidal rule on the grid of sum_i max(tau_i v_i, 0)), m the
robot's mass, d the distance travelled. Writes DIR/cot.csv, and DIR/cot.png when matplotlib is
installed.
"""
import argparse
import csv
import pathlib
import re
import tempfile

import numpy as np

import colloco

ROOT = pathlib.Path(__file__).resolve().parents[1]
TROT = ROOT / "scenarios/trot.yaml"
GRAVITY = 9.81


def trot_at(speed, folder):
    """trot.yaml with the base_x shift of `speed`, written to `folder` (paths made absolute)."""
    text = TROT.read_text().replace("../models/", str(ROOT / "models") + "/")
    shift = speed * half_cycle_duration(text)
    text, n = re.subn(r"shift: \{base_x: [0-9.eE+-]+\}", f"shift: {{base_x: {shift!r}}}", text)
    if n != 1:
        raise RuntimeError(f"{TROT}: expected one base_x shift in the mirror linkage")
    path = pathlib.Path(folder) / f"trot_{speed:g}.yaml"
    path.write_text(text.replace("name: trot\n", f"name: trot_{speed:g}\n"))
    return path, shift


def half_cycle_duration(text):
    """The sum of the durations of the `phases:` entries of a scenario's text [s]."""
    block = re.search(r"^phases:\n(.*?)(?=^\S)", text, re.M | re.S)
    if block is None:
        raise RuntimeError(f"{TROT}: expected a phases list")
    durations = re.findall(r"^\s+(?:- )?duration:\s*([0-9.eE+-]+)", block.group(1), re.M)
    if not durations:
        raise RuntimeError(f"{TROT}: expected a duration in each phase")
    return sum(float(d) for d in durations)


def planned_speed(solution):
    """The plan's mean forward speed over its phases: base_x travelled over the time [m/s]."""
    first, last = solution.trajectory.phases[0], solution.trajectory.phases[-1]
    x0 = first.states_by_name["base_x"][0]
    x1 = last.states_by_name["base_x"][-1]
    return float((x1 - x0) / (last.times[-1] - first.times[0]))


def positive_work(phase, model):
    """Positive mechanical work of the joint torques over the phase [J]."""
    states, controls = phase.states_by_name, phase.controls_by_name
    power = np.zeros(len(phase.times))
    for joint in model.joint_names:
        if f"{joint}_effort" in controls:
            power += np.maximum(controls[f"{joint}_effort"] * states[f"{joint}_velocity"], 0.0)
    return float(np.sum(0.5 * (power[1:] + power[:-1]) * np.diff(phase.times)))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--speeds", type=float, nargs="+", default=[0.05, 0.1, 0.15, 0.2])
    parser.add_argument("--out", default="renders/trot_speed_sweep")
    parser.add_argument("--no-replay", action="store_true", help="solve only")
    args = parser.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for speed in args.speeds:
            path, distance = trot_at(speed, tmp)
            scenario = colloco.load_scenario(str(path))
            solution = colloco.optimize(scenario)
            work = sum(positive_work(p, scenario.model) for p in solution.trajectory.phases)
            cot = work / (scenario.model.total_mass * GRAVITY * distance)
            passed = ""
            if solution.converged and not args.no_replay:
                passed = colloco.replay(scenario, solution, out_dir=str(out / path.stem)).passed
            rows.append({"speed_m_s": speed, "planned_speed_m_s": planned_speed(solution),
                         "converged": solution.converged,
                         "objective": solution.objective, "positive_work_J": work,
                         "cost_of_transport": cot, "replay_passed": passed})
            print(f"speed {speed:g} m/s: {solution.status}, CoT {cot:.4f}, replay passed {passed}")

    with open(out / "cot.csv", "w", newline="") as f:
        writer = csv.DictWriter(f, fieldnames=list(rows[0]))
        writer.writeheader()
        writer.writerows(rows)
    print(f"wrote {out / 'cot.csv'}")
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return
    fig, ax = plt.subplots(figsize=(5, 3.5))
    ax.plot([r["speed_m_s"] for r in rows], [r["cost_of_transport"] for r in rows], "o-")
    ax.set_xlabel("forward speed [m/s]")
    ax.set_ylabel("cost of transport (planned)")
    ax.set_title("Quadruped trot")
    fig.tight_layout()
    fig.savefig(out / "cot.png", dpi=120)
    print(f"wrote {out / 'cot.png'}")


if __name__ == "__main__":
    main()
