from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from walkctl.robots.acrobot import Acrobot
from walkctl.trajectories.pseudo_passive import PseudoPassiveReference

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_EXPERIMENT = ROOT / "experiments" / "acrobot_pseudo_passive.yaml"


@pytest.fixture(scope="session")
def robot() -> Acrobot:
    return Acrobot.create()


@pytest.fixture(scope="session")
def compass() -> Acrobot:
    return Acrobot.create(hip_mass=10.0)


@pytest.fixture(scope="session")
def reference(robot):
    return PseudoPassiveReference.tune(robot, step_length=0.25, step_time=0.7)


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
