"""Suite-wide fixtures: runs log into a temporary folder, never into the user's run folder, and the fragile
planner's evaluation cache lives in a temporary folder too, never in ``~/.cache/graspopt``."""

from __future__ import annotations

import os
import sys

# The suite's linear algebra is tiny, as the CLI's (graspopt/cli.py sets the same): OpenBLAS's thread pool only
# contends for the 2 cores (a targeted STU run measured 324 s with it against 41 s without, on a loaded machine).
# Set before NumPy is first imported; an explicit setting of the user wins.
if "numpy" not in sys.modules:
    os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import pytest  # noqa: E402


@pytest.fixture(autouse=True, scope="session")
def _run_logs_in_tmp(tmp_path_factory):
    mp = pytest.MonkeyPatch()
    mp.setenv("GRASPOPT_RUN_DIR", str(tmp_path_factory.mktemp("runs")))
    mp.setenv("GRASPOPT_CACHE", str(tmp_path_factory.mktemp("cache")))
    yield
    mp.undo()
