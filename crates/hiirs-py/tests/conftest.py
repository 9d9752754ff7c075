"""Shared fixtures: small random batches of HIIRS designs on the paper's ranges."""

import numpy as np
import pytest

import hiirs


@pytest.fixture
def designs():
    """Twelve HIIRS designs drawn on the paper's ranges of R, D_c, q_m (seeded)."""
    rng = np.random.default_rng(11)
    return {k: rng.uniform(lo, hi, 12) for k, (lo, hi) in hiirs.PAPER_VARIABLES.items()}


def close(a, b, rel=1e-12):
    """Elementwise |a − b| ≤ rel·|b| (and exact zeros stay zero)."""
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    return a.shape == b.shape and bool(np.all(np.abs(a - b) <= rel * np.abs(b)))
