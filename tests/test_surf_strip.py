"""The breaker strip (viz/surf_figures.py): which moments of a breaker it shows, and that it
stacks exactly those frames."""

import numpy as np
import pytest
from PIL import Image

from taichi_sph.viz.surf_figures import breaker_strip, strip_times

T = 0.8


def test_strip_shows_the_breakers_moments():
    """With the analysis's evidence: steep face, overturn, touchdown, splash-up and second
    jet, in time order; an event more than T before breaking is not this breaker's and is
    left out; with fewer than three moments known: five frames from T/4 before breaking to
    3T/8 after."""
    breaker = {"evidence": {"steep_face": {"t": 8.64}, "t_touchdown": 8.86,
                            "splash_up": {"t": 8.90}, "second_jet": {"t": 9.02}}}
    assert strip_times(breaker, 8.72, T) == [8.64, 8.72, 8.86, 8.90, 9.02]
    breaker["evidence"]["steep_face"]["t"] = 7.0
    assert strip_times(breaker, 8.72, T) == [8.72, 8.86, 8.90, 9.02]
    assert strip_times({}, 8.72, T) == pytest.approx([8.52, 8.72, 8.82, 8.92, 9.02])


def test_strip_stacks_the_nearest_frames(tmp_path):
    """Three 4 x 6 frames of one colour each at t = 0, 1, 2 s; asked for 0.9 and 2.1 s the
    strip is frames 1 and 2, one above the other, pixel for pixel (a time asked twice shows
    its frame once)."""
    paths = []
    for i, colour in enumerate([(255, 0, 0), (0, 255, 0), (0, 0, 255)]):
        paths.append(tmp_path / f"{i}.png")
        Image.fromarray(np.full((4, 6, 3), colour, np.uint8)).save(paths[-1])
    frames = {"frames": paths, "times": [0.0, 1.0, 2.0]}
    out = breaker_strip(frames, [0.9, 2.1, 2.0], tmp_path / "strip.png")
    strip = np.asarray(Image.open(out))
    assert strip.shape == (8, 6, 3)
    assert (strip[:4] == (0, 255, 0)).all() and (strip[4:] == (0, 0, 255)).all()
