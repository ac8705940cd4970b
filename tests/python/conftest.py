"""Shared set-up of the Python module's tests (run by ctest as python_tests, PYTHONPATH=build/python)."""
import os
import pathlib

import pytest

import auvform

SOURCE_DIR = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture
def short_scenario():
    """The built-in default over 40 s instead of 400 s (late window t >= 20 s)."""
    sc = auvform.Scenario.default()
    sc.update({"integrator.t_final": 40, "adversary.start": 20, "adversary.horizon": 40})
    return sc


@pytest.fixture
def cli():
    """The auvform binary of this build tree (AUVFORM_BINARY, set by ctest)."""
    path = os.environ.get("AUVFORM_BINARY", str(SOURCE_DIR / "build" / "app" / "auvform"))
    assert os.access(path, os.X_OK), f"no auvform binary at {path}"
    return path


def no_temporary_files(directory):
    """The names of the atomic writes' temporary files left in `directory` (none expected)."""
    return [p.name for p in pathlib.Path(directory).iterdir() if ".tmp-" in p.name]
