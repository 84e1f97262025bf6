# SPDX-License-Identifier: MIT
# Shared fixtures of the Python module's tests (docs/PYTHON.md). CTest runs them with
# PYTHONPATH=<build>/python and VOLSIG_CLI=<build>/apps/volsig/volsig.
import os
import pathlib
import subprocess

import numpy as np
import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
DATA = ROOT.parent / "shared" / "data"


def shared_file(relative):
    """A file of ../shared/data, or a skip with the reason when it is absent."""
    path = DATA / relative
    if not path.is_file():
        pytest.skip(f"{path} is absent (the shared datasets are not beside this clone)")
    return path


@pytest.fixture
def cli():
    """Runs the volsig command line; returns the completed process (check=True)."""
    exe = os.environ.get("VOLSIG_CLI")
    if not exe or not os.path.exists(exe):
        pytest.skip("VOLSIG_CLI does not name the built volsig command")

    def run(*args):
        return subprocess.run([exe, "--quiet", *map(str, args)], check=True, capture_output=True, text=True)

    return run


@pytest.fixture
def asymmetric():
    """A 3 × 4 × 5 (nz, ny, nx) array whose every value is different: value = 100z + 10y + x."""
    z, y, x = np.meshgrid(np.arange(3), np.arange(4), np.arange(5), indexing="ij")
    return (100 * z + 10 * y + x).astype(np.float32)
