"""Shared fixtures: the reference data folder and seeded random generators."""

import pathlib

import numpy as np
import pytest

DATA = pathlib.Path(__file__).parent / "data"


@pytest.fixture
def rng():
    """A seeded generator, so that every randomized test is reproducible."""
    return np.random.default_rng(20261214)
