"""A short, coarse run of case 2 on its 1/5 beach: no fluid particle gets below the slope,
and the run's frames and GIF are there, one per snapshot, of the asked size."""

import numpy as np
from PIL import Image

from taichi_sph.case.geometry import distance_to_polyline
from taichi_sph.rundir import load_snapshot

# case 2's beach with a shallower flume (0.2 m) so that it runs in well under a minute (too
# short for the absorbing paddle to learn its own waves, so without it; one gauge, so no
# reflection analysis)
CASE = ("case2", "numerics.dx=0.01", "geometry.water_depth=0.2", "geometry.height=0.3",
        "geometry.beach_toe=0.8", "wave.H0=0.06", "wave.ramp_periods=1.0", "gauges.x=[0.5]",
        "reflection.gauges=[]",
        "case.t_end=1.0", "case.snapshot_every=0.1", "wave.absorption=none", "output.vtk=false")


def test_fluid_stays_above_the_beach(run_small):
    """In every snapshot every fluid particle is on the water side of the bed-and-beach
    polyline, at a distance of at least a fifth of the Lennard-Jones range r0 = dx/2 (the
    wall force grows as (r0/r)^12 and keeps particles out of the last part of it)."""
    out, summary, cfg = run_small(*CASE, render=True)
    assert summary["status"] == "completed"
    bed = next(w for w in summary["walls"] if w["name"] == "bed and beach")
    dx = summary["dx"]
    for s in summary["snapshots"]:
        snap = load_snapshot(out / s["file"])
        x = snap["pos"][snap["kind"] == 0]
        dist, signed = distance_to_polyline(x.astype(float), np.asarray(bed["points"]))
        assert np.all(signed > 0), s["t"]
        assert dist.min() > 0.1 * dx, (s["t"], dist.min())


def test_frames_and_gif(run_small):
    """One frame per snapshot, 960 px wide with an even height, and a GIF of as many frames."""
    out, summary, cfg = run_small(*CASE, render=True)
    frames = sorted((out / "frames").glob("*.png"))
    assert len(frames) == len(summary["snapshots"]) == 11
    w, h = Image.open(frames[0]).size
    assert w == 960 and h % 2 == 0
    gif = Image.open(out / "animation.gif")
    assert gif.n_frames == len(frames) and gif.size == (w, h)
