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
    import kingdon  # the oracle: its tests fail (never skip) when it is missing
    # e1..e4 square to +1, e5 to -1: e4 = e+, e5 = e-; cgakin stores the null basis and
    # converts with to_orthonormal / from_orthonormal (_oracle.py).
    return kingdon.Algebra(4, 1)
