"""The example scripts compile; the dynamics one runs on a few states."""
import os
import py_compile
import subprocess
import sys

import pytest

EXAMPLES = ["dynamics_timing.py", "trot_speed_sweep.py"]


@pytest.mark.parametrize("name", EXAMPLES)
def test_example_compiles(source_dir, name, tmp_path):
    py_compile.compile(str(source_dir / "examples" / name), cfile=str(tmp_path / "x.pyc"),
                       doraise=True)


def test_dynamics_example_runs(source_dir):
    proc = subprocess.run([sys.executable, str(source_dir / "examples/dynamics_timing.py"),
                           "-n", "20"], capture_output=True, text=True, env=os.environ.copy())
    assert proc.returncode == 0, proc.stderr
    assert "aba_derivatives" in proc.stdout and "us per call" in proc.stdout


def test_trot_sweep_example_runs_one_speed(source_dir, tmp_path):
    proc = subprocess.run([sys.executable, str(source_dir / "examples/trot_speed_sweep.py"),
                           "--speeds", "0.1", "--no-replay", "--out", str(tmp_path)],
                          capture_output=True, text=True, env=os.environ.copy())
    assert proc.returncode == 0, proc.stderr
    rows = (tmp_path / "cot.csv").read_text().splitlines()
    assert len(rows) == 2
    assert rows[0].startswith("speed_m_s,planned_speed_m_s,converged,")
    speed, planned, converged = rows[1].split(",")[:3]
    assert speed == "0.1" and converged == "True"
    # the plan's own base travel over its duration is the speed asked for
    assert abs(float(planned) - 0.1) < 1e-3, planned
