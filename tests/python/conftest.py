"""Shared fixtures of the Python suite: paths of the source tree and the colloco binary."""
import os
import pathlib
import subprocess

import pytest

SOURCE_DIR = pathlib.Path(os.environ.get("COLLOCO_SOURCE_DIR",
                                         pathlib.Path(__file__).resolve().parents[2]))
COLLOCO_BINARY = os.environ.get("COLLOCO_BINARY", str(SOURCE_DIR / "build" / "colloco"))


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def run_cli(*args, check=True):
    """Runs the colloco CLI; returns the CompletedProcess (text mode). The binary gets the
    environment without LD_PRELOAD: under AddressSanitizer the interpreter runs with the
    sanitizer's shared runtime preloaded (tests/CMakeLists.txt), which the sanitized binary,
    linked with the runtime itself, would refuse as a second one."""
    env = {k: v for k, v in os.environ.items() if k != "LD_PRELOAD"}
    proc = subprocess.run([COLLOCO_BINARY, *map(str, args)], capture_output=True, text=True,
                          env=env)
    if check and proc.returncode != 0:
        raise AssertionError(f"colloco {' '.join(map(str, args))} exited {proc.returncode}: "
                             f"{proc.stderr}")
    return proc


@pytest.fixture(scope="session")
def cli():
    return run_cli
