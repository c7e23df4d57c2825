"""Positions sharing a mesh and the symmetry of each mesh (fem/grouping.py, numpy only)."""

import numpy as np
import pytest

from fem.checks import Profile
from fem.grouping import choose_symmetry, group_positions

A = 4.29e-3  # contact semi-length [m] (scene with delta0 = 40 um)


def _cosine(lam=3 * A, half=0.06):
    x = np.linspace(-half, half, 2401)
    return x, 5e-6 * np.cos(2 * np.pi * x / lam)


def test_groups_hold_positions_within_the_span_of_their_first():
    """A group takes the positions within span of its first; the next one starts a new group."""
    pos = np.array([0.0, 0.4, 0.5, 0.51, 1.2, 5.0])
    groups = group_positions(pos, 0.5)
    assert [g.tolist() for g in groups] == [[0, 1, 2], [3], [4], [5]]
    assert np.concatenate(groups).tolist() == list(range(pos.size))


def test_auto_symmetry():
    """auto: quarter on a crest or trough of line roughness, half between them or for two
    positions, full for roughness that differs between lateral lines."""
    x, r = _cosine()
    lam = 3 * A
    assert choose_symmetry("auto", Profile(x, r, None, np.array([0.0])), A) == "quarter"
    assert choose_symmetry("auto", Profile(x, r, None, np.array([lam / 4])), A) == "half"
    assert choose_symmetry("auto", Profile(x, r, None, np.array([0.0, lam / 2])), A) == "half"
    lat = np.linspace(-0.01, 0.01, 5)
    r2 = np.outer(r, [0.0, 0.5, 1.0, 1.5, 2.0])
    assert choose_symmetry("auto", Profile(x, r2, lat, np.array([0.0])), A) == "full"
    assert choose_symmetry("auto", Profile(None, None, None, np.array([0.0])), A) == "quarter"


def test_explicit_symmetry_is_checked():
    """An explicit quarter needs one position with even roughness; half needs roughness even
    in y."""
    x, r = _cosine()
    with pytest.raises(ValueError, match="even about"):
        choose_symmetry("quarter", Profile(x, r, None, np.array([A])), A)
    lat = np.linspace(-0.01, 0.01, 5)
    r2 = np.outer(r, [0.0, 0.5, 1.0, 1.5, 2.0])
    with pytest.raises(ValueError, match="even in y"):
        choose_symmetry("half", Profile(x, r2, lat, np.array([0.0])), A)
    assert choose_symmetry("half", Profile(x, r, None, np.array([0.0])), A) == "half"
