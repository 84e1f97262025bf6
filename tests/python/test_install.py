# SPDX-License-Identifier: MIT
# `cmake --install` puts a package that imports from the prefix alone, stubs included.
import os
import pathlib
import subprocess
import sys

import pytest


def test_installed_package_imports_from_the_prefix(tmp_path):
    build = os.environ.get("VOLSIG_BUILD_DIR")
    if not build:
        pytest.skip("VOLSIG_BUILD_DIR does not name the build folder")
    subprocess.run(["cmake", "--install", build, "--prefix", str(tmp_path)], check=True, capture_output=True)
    packages = list(tmp_path.glob("lib/python3*/site-packages/volsig"))
    assert len(packages) == 1, list(tmp_path.rglob("*"))
    assert (packages[0] / "_core.pyi").is_file() and (packages[0] / "py.typed").is_file()
    env = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}
    env["PYTHONPATH"] = str(packages[0].parent)
    out = subprocess.run([sys.executable, "-c", "import volsig, numpy; print(volsig.__file__);"
                          "print(volsig.Dataset.from_numpy(numpy.ones((2, 2, 2))).values().sum())"],
                         check=True, capture_output=True, text=True, env=env, cwd=tmp_path).stdout.split()
    assert pathlib.Path(out[0]).is_relative_to(tmp_path) and float(out[1]) == 8.0
