"""Shared fixtures: the paper's Fig. 7 set-up and small helpers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tetherdyn import System, Tether, system_preset

R_MOON = 1738.0


@pytest.fixture
def moon_earth() -> System:
    return system_preset("moon")


@pytest.fixture
def fig7_tether() -> Tether:
    """L = 40 km, equal 500 kg end masses, massless cable, 10-minute spin period."""
    return Tether.from_period(40.0, 600.0)


def fig7_elements():
    """a = 2R, e = 0.1, i = 51.601812 deg, raan = 0, argp = 90 deg, M = 0 (rad)."""
    return 2 * R_MOON, 0.1, math.radians(51.601812), 0.0, math.pi / 2, 0.0


@pytest.fixture
def rng():
    return np.random.default_rng(20261213)
