"""Shared test helpers: paths, optional shared data, SUMO subprocess runs."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
#: ../shared next to the repository (present on development machines, absent for users).
SHARED = Path(os.environ.get("I24SIM_SHARED", REPO.parent / "shared"))


@pytest.fixture(scope="session")
def shared_reference() -> Path:
    """The I-24 reference folder of ../shared (skips when absent)."""
    path = SHARED / "reference" / "i24"
    if not path.is_dir():
        pytest.skip("../shared/reference/i24 is not available")
    return path


@pytest.fixture(scope="session")
def shared_trajectories() -> Path:
    """The real I-24 leader trajectories of ../shared/data (skips when absent)."""
    path = SHARED / "data" / "i24_trajectories"
    if not path.is_dir() or not any(path.glob("*.csv")):
        pytest.skip("../shared/data/i24_trajectories is not available")
    return path


@pytest.fixture(scope="session")
def shared_motion_waves() -> Path:
    """The real I-24 MOTION wave events of ../shared/reference (skips when absent)."""
    path = SHARED / "reference" / "i24_motion_waves"
    if not path.is_dir():
        pytest.skip("../shared/reference/i24_motion_waves is not available")
    return path


#: The CIRCLES RL checkpoint of ../shared (issue 25; never copied into the repository).
CIRCLES_RL_CHECKPOINT = (
    SHARED / "reference" / "circles_rl" / "2021_08_vandertest_controller" / "checkpoint_800.zip"
)


@pytest.fixture(scope="session")
def circles_rl_checkpoint() -> Path:
    """The CIRCLES 2021 PPO checkpoint of ../shared/reference/circles_rl (skips when absent)."""
    if not CIRCLES_RL_CHECKPOINT.is_file():
        pytest.skip("../shared/reference/circles_rl is not available")
    return CIRCLES_RL_CHECKPOINT
