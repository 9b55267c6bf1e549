"""Shared fixtures: where the scenarios and the swarm binary are.

ctest runs these with PYTHONPATH=<build>/python and SWARM_BIN=<build>/bin/swarm.
"""
import os
import pathlib

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]


@pytest.fixture(scope="session")
def scenarios():
    return ROOT / "scenarios"


@pytest.fixture(scope="session")
def swarm_bin():
    path = os.environ.get("SWARM_BIN", str(ROOT / "build" / "bin" / "swarm"))
    if not os.path.exists(path):
        pytest.fail(f"no swarm binary at {path}; set SWARM_BIN")
    return path
