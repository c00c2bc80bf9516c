"""Fixtures of the Python suite: where the CLI, the sources and the data folder are (ctest sets
TABLECLEAR_CLI, TABLECLEAR_SOURCE_DIR and TABLECLEAR_DATA_DIR; python/CMakeLists.txt)."""

import json
import os
import subprocess
from pathlib import Path

import pytest

SOURCE_DIR = Path(os.environ.get("TABLECLEAR_SOURCE_DIR", Path(__file__).resolve().parents[2]))
DATA_DIR = Path(os.environ.get("TABLECLEAR_DATA_DIR", SOURCE_DIR / "data"))
CLI = os.environ.get("TABLECLEAR_CLI", str(SOURCE_DIR / "build/apps/tableclear/tableclear"))


@pytest.fixture(scope="session")
def data_dir():
    """The repository's data/ folder: scenes (scenes/thesis) and real captures (captures)."""
    return DATA_DIR


@pytest.fixture(scope="session")
def source_dir():
    return SOURCE_DIR


def run_cli(*args, check=True):
    """Runs `tableclear ARGS…`; returns the CompletedProcess."""
    r = subprocess.run([CLI, *map(str, args)], capture_output=True, text=True)
    if check and r.returncode != 0:
        raise AssertionError(f"tableclear {' '.join(map(str, args))} exited {r.returncode}:\n"
                             f"{r.stderr}")
    return r


@pytest.fixture(scope="session")
def cli():
    return run_cli


TIMING_KEYS = {"timings_ms", "time_ms", "times_ms", "ms", "timings_s", "path_planning_ms_median"}


def timing_free(doc):
    """The document without its wall times (those of pipeline::timingFreeJson and the summary's)."""
    if isinstance(doc, dict):
        return {k: timing_free(v) for k, v in doc.items() if k not in TIMING_KEYS}
    if isinstance(doc, list):
        return [timing_free(v) for v in doc]
    return doc


def read_json(path):
    with open(path) as f:
        return json.load(f)
