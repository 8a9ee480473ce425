"""Shared fixtures: the fieldtrack executable of this build (FIELDTRACK_EXE, set by CTest)."""

import os
import subprocess

import pytest

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE_DIR = os.path.dirname(os.path.dirname(HERE))


@pytest.fixture(scope="session")
def fieldtrack_exe():
    exe = os.environ.get("FIELDTRACK_EXE")
    if not exe or not os.access(exe, os.X_OK):
        pytest.fail("FIELDTRACK_EXE must name the fieldtrack executable of this build (CTest sets it)")
    return exe


def run_cli(exe, *args):
    """Runs the fieldtrack command line; returns (exit status, stdout, stderr)."""
    p = subprocess.run([exe, *args], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr
