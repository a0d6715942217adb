"""Shared fixtures: seeded random numbers, the kingdon oracle and converters."""
import numpy as np
import pytest
from hypothesis import settings

settings.register_profile("cgakin", derandomize=True, deadline=None, max_examples=200)
settings.load_profile("cgakin")


@pytest.fixture
def rng():
    return np.random.default_rng(20070829)


@pytest.fixture(scope="session")
def kalg():
    kingdon = pytest.importorskip("kingdon")
    # e1..e4 square to +1, e5 to -1: e4 = e+, e5 = e-, keys are the same bitmasks.
    return kingdon.Algebra(4, 1)
