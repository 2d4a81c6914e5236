"""The float reading model of a firing group equals the numpy one, bit for bit."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from fuzzynav.sensors.sonar import SonarRing

_RAYS = st.lists(st.one_of(st.floats(0.0, 12.0), st.just(np.inf), st.just(10.7),
                           st.just(0.15)), min_size=20, max_size=20)


@settings(deadline=None, max_examples=200)
@given(rays=_RAYS, seed=st.integers(0, 2**32 - 1), lost=st.booleans(),
       dropout=st.sampled_from([0.0, 0.3]), noise=st.sampled_from([0.0, 0.01, 0.2]))
def test_group_float_path_matches_the_numpy_path(rays: list[float], seed: int, lost: bool,
                                                 dropout: float, noise: float) -> None:
    ring = SonarRing(blanking="lost" if lost else "clamp", dropout=dropout, noise=noise)
    members = ring._group_members[0]
    ref = ring._readings(np.array([rays]))
    nearest = ring._nearest(rays)
    assert np.array(nearest).tobytes() == ref[0].tobytes()
    a, b = np.random.default_rng(seed), np.random.default_rng(seed)
    want = ring._randomise(ref, members, a)[0]
    got = np.array(ring._noisy(nearest, b))
    assert got.tobytes() == want.tobytes()
    assert a.random() == b.random()  # the same number of draws
