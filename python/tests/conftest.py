"""Shared fixtures: the CLI of the same build (DEM_CLI, set by ctest) and the source tree."""
import os
import subprocess

import pytest

SRC = os.environ.get("DEM_SOURCE_DIR", os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..")))
CLI = os.environ.get("DEM_CLI", os.path.join(SRC, "build", "openmp", "dem"))


def scene_path(name):
    return os.path.join(SRC, "scenes", name)


@pytest.fixture
def cli():
    if not os.path.exists(CLI):
        pytest.fail("the dem CLI of this build is missing: %s (ctest sets DEM_CLI)" % CLI)

    def run(*args, check=True):
        r = subprocess.run([CLI] + [str(a) for a in args], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError("dem %s exited %d:\n%s" % (" ".join(map(str, args)), r.returncode, r.stderr))
        return r
    return run


def backend():
    import dem
    return dem._dem.backends()[0]
