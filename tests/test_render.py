"""Tests of the headless renderer (taichi_sph.viz) on a tiny synthetic run directory.

The run directory is written here by hand in the format of docs/run_directory.md (no solver
involved): a flume with a moving paddle at x = 0, a bed and a right wall, a block of fluid on
a square lattice whose velocity changes with time, and in the last snapshot a small patch of
very fast particles.
"""

import json
import math
from pathlib import Path

import imageio.v3 as iio
import numpy as np
import pytest
from matplotlib import colormaps

from taichi_sph.case.geometry import lattice
from taichi_sph.case.geometry import sample_polyline as sample
from taichi_sph.rundir import load_snapshot, load_summary
from taichi_sph.viz import frames, style, surf_figures

DX = 0.02
H = 1.3 * DX
DEPTH = 0.4
LENGTH = 2.0
TIMES = [0.0, 0.25, 0.5, 0.75]
U_BULK = 0.9  # bulk speed at the last snapshot (grows linearly from 0)
U_HOT = 3.0  # the fast patch in the last snapshot, above the colour scale
HOT_CENTRE = (1.51, 0.21)  # centre of the 3 x 3 fast patch (a lattice point)
STROKE = 0.03  # paddle displacement amplitude


def paddle_x(t):
    return STROKE * math.sin(2 * math.pi * t / 1.0)


def make_run(run_dir: Path):
    """Write summary.json and four snapshots; return the fluid speeds of each snapshot."""
    walls = [
        {"name": "paddle", "points": [[0.0, 0.6], [0.0, 0.0]], "moving": True},
        {"name": "bed", "points": [[-0.1, 0.0], [LENGTH, 0.0]], "moving": False},
        {"name": "right wall", "points": [[LENGTH, 0.0], [LENGTH, 0.6]], "moving": False},
    ]
    fluid = lattice(0.0, LENGTH, 0.0, DEPTH, DX)
    paddle = sample(walls[0]["points"], DX / 2)
    fixed = np.concatenate([sample(w["points"], DX / 2) for w in walls[1:]])
    hot = (np.abs(fluid[:, 0] - HOT_CENTRE[0]) < 1.5 * DX) & \
          (np.abs(fluid[:, 1] - HOT_CENTRE[1]) < 1.5 * DX)
    assert hot.sum() == 9
    (run_dir / "snapshots").mkdir(parents=True)
    speeds, entries = [], []
    for i, t in enumerate(TIMES):
        u = U_BULK * t / TIMES[-1]
        vel_f = np.zeros_like(fluid)
        vel_f[:, 0] = u
        if i == len(TIMES) - 1:
            vel_f[hot] = (0.0, -U_HOT)
        pp = paddle.copy()
        pp[:, 0] += paddle_x(t)
        pos = np.concatenate([fluid, pp, fixed])
        vel = np.concatenate([vel_f, np.zeros((len(pp) + len(fixed), 2))])
        kind = np.concatenate([np.zeros(len(fluid), np.int32), np.full(len(pp), 2, np.int32),
                               np.ones(len(fixed), np.int32)])
        np.savez(run_dir / "snapshots" / f"{i:05d}.npz", t=np.float64(t), pos=pos, vel=vel,
                 rho=np.full(len(pos), 1000.0), p=np.zeros(len(pos)), kind=kind)
        entries.append({"index": i, "t": t, "file": f"snapshots/{i:05d}.npz"})
        speeds.append(np.hypot(vel_f[:, 0], vel_f[:, 1]))
    summary = {
        "format_version": 1, "case": "synthetic", "dx": DX, "h": H, "rho0": 1000.0,
        "c0": 20.0, "g": 9.81, "n_fluid": len(fluid), "n_boundary": len(paddle) + len(fixed),
        "steps": 100, "t": TIMES[-1], "t_end": TIMES[-1], "status": "completed",
        "domain": {"x_min": -0.1 - 4 * H, "x_max": LENGTH + 4 * H, "y_min": -4 * H,
                   "y_max": 0.8},
        "still_water_level": DEPTH, "walls": walls, "snapshots": entries,
    }
    (run_dir / "summary.json").write_text(json.dumps(summary, indent=1))
    return speeds


@pytest.fixture(scope="module")
def run(tmp_path_factory):
    run_dir = tmp_path_factory.mktemp("run")
    speeds = make_run(run_dir)
    result = frames.render_run(run_dir, width=480, fps=5)
    return run_dir, speeds, result


def test_frames_one_per_snapshot_with_requested_size(run):
    """One frames/NNNNN.png per snapshot, named by snapshot index, each exactly the requested
    width (480 px) and an even height (GIF/MP4 friendly). Exact: sizes are integers."""
    run_dir, _, result = run
    assert [Path(p).name for p in result["frames"]] == [f"{i:05d}.png"
                                                        for i in range(len(TIMES))]
    for p in result["frames"]:
        img = iio.imread(p)
        assert img.shape[1] == 480
        assert img.shape[0] % 2 == 0
        assert (img.shape[1], img.shape[0]) == tuple(result["size"])


def test_explicit_height_is_rounded_to_even(tmp_path):
    """An odd requested height (301) comes out as the next even number, width exact."""
    with_tmp = tmp_path / "run"
    make_run(with_tmp)
    summary = load_summary(with_tmp)
    snap = load_snapshot(with_tmp / "snapshots" / "00001.npz")
    info = frames.render_frame(snap, summary, with_tmp / "one.png", vmax=1.0, width=400,
                               height=301, zoom=(1.0, 2.1, -0.1, 0.6))
    img = iio.imread(info["path"])
    assert img.shape[:2] == (302, 400)


def test_gif_has_one_frame_per_snapshot(run, tmp_path):
    """animation.gif holds as many frames as snapshots were rendered (exact count); `every`
    thins both frames and GIF."""
    run_dir, _, result = run
    assert Path(result["gif"]) == run_dir / "animation.gif"
    gif = iio.imread(result["gif"], index=None)
    assert gif.shape[0] == len(TIMES)
    assert gif.shape[1:3] == tuple(reversed(result["size"]))
    other = tmp_path / "thin"
    make_run(other)  # a fresh copy: rendering it must not overwrite the shared frames
    thin = frames.render_run(other, width=320, every=2)
    assert len(thin["frames"]) == 2
    assert iio.imread(thin["gif"], index=None).shape[0] == 2


def test_nice_ceil():
    """The rounding-up used for the colour scale: next of 1, 1.2, 1.5, 2, 2.5, 3, 4, 5, 6, 8
    times a power of ten; exact values stay; zero gives a small positive scale."""
    assert style.nice_ceil(2.0) == 2.0
    assert style.nice_ceil(0.9) == 1.0
    assert style.nice_ceil(1.23) == 1.5
    assert style.nice_ceil(0.071) == 0.08
    assert style.nice_ceil(8.5) == 10.0
    assert style.nice_ceil(0.3) == 0.3
    assert 0 < style.nice_ceil(0.0) <= 1e-3


def test_vmax_is_rounded_995th_percentile_of_fluid_speed(run):
    """Default vmax = nice_ceil(99.5th percentile of fluid |u| pooled over all snapshots):
    the 9 fast particles (0.11 % of the pool) do not set the scale, the bulk speed 0.9 does,
    rounded up to 1.0. Exact: same arithmetic."""
    _, speeds, result = run
    p = np.percentile(np.concatenate(speeds), 99.5)
    assert p == pytest.approx(U_BULK)
    assert result["vmax"] == style.nice_ceil(p) == 1.0
    assert p <= result["vmax"] <= 1.34 * p


def _pixel(result, x, y):
    left, top, right, bottom = result["axes_px"]
    x0, x1, y0, y1 = result["window"]
    col = left + (x - x0) / (x1 - x0) * (right - left)
    row = top + (y1 - y) / (y1 - y0) * (bottom - top)
    return int(row), int(col)


def test_colour_scale_is_what_the_snapshots_hold(run):
    """The pixel at the centre of the fast patch (|u| = 3 > vmax) is the colormap's top
    colour, and a bulk particle at t = 0.5 (|u| = 0.6) has colormap(0.6 / vmax): the frame
    colours are the snapshot speeds on the fixed scale. Tolerance 4/255 per channel for the
    colormap's 256-entry table plus rounding; the pixel is in a marker's interior (markers
    are ~9 px wide here), so antialiasing does not enter."""
    _, _, result = run
    cmap = colormaps[style.CMAP]
    img = iio.imread(result["frames"][-1])[..., :3].astype(int)
    r, c = _pixel(result, *HOT_CENTRE)
    top = np.round(np.array(cmap(1.0)[:3]) * 255)
    assert np.abs(img[r, c] - top).max() <= 4, (img[r, c], top)
    img2 = iio.imread(result["frames"][2])[..., :3].astype(int)
    r, c = _pixel(result, 0.81, 0.21)
    expect = np.round(np.array(cmap(0.6 / result["vmax"])[:3]) * 255)
    assert np.abs(img2[r, c] - expect).max() <= 4, (img2[r, c], expect)


def test_time_stamp_is_snapshot_time(run):
    """Each frame's title (read back from the figure's text artist) is 't = <snapshot t> s'
    with three decimals; exact string comparison."""
    _, _, result = run
    assert result["times"] == TIMES
    assert result["titles"] == [style.frame_title(t) for t in TIMES]
    assert style.frame_title(0.25) == "t = 0.250 s"


def test_paddle_drawn_at_particle_position(run):
    """The moving wall's shift is the mean x of the kind-2 particles minus the polyline's x:
    here exactly the imposed displacement (1e-12: float round-off only)."""
    run_dir, _, _ = run
    summary = load_summary(run_dir)
    for i, t in enumerate(TIMES):
        snap = load_snapshot(run_dir / "snapshots" / f"{i:05d}.npz")
        assert style.paddle_shift(snap, summary) == pytest.approx(paddle_x(t), abs=1e-12)


def test_plot_profiles_writes_png(run, tmp_path):
    """plot_profiles writes a non-empty PNG, picks the snapshots nearest the asked times,
    and (still water) eta = 0 within dx/4 in the middle of the flume."""
    run_dir, _, _ = run
    out = surf_figures.plot_profiles(run_dir, [0.1, 0.6], tmp_path / "profiles.png")
    img = iio.imread(out["path"])
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    assert img[..., :3].std() > 0
    assert out["times"] == [0.0, 0.5]
    mid = (out["x"] > 0.2) & (out["x"] < 1.8)
    for eta in out["eta"]:
        assert np.all(np.abs(eta[mid]) < DX / 4)


def test_plot_velocity_vectors_writes_png(run, tmp_path):
    """plot_velocity_vectors writes a non-empty PNG and marks the fastest particle: at
    t = 0.75 the fast patch (|u| = 3, exact) around HOT_CENTRE (within 1.5 dx)."""
    run_dir, _, _ = run
    out = surf_figures.plot_velocity_vectors(run_dir, 0.7, tmp_path / "vectors.png",
                                       zoom=(1.0, 2.0, -0.05, 0.5), stride=2)
    img = iio.imread(out["path"])
    assert img.ndim == 3 and img.shape[0] > 100 and img[..., :3].std() > 0
    assert out["t"] == 0.75
    assert out["max_speed"] == pytest.approx(U_HOT)
    assert np.hypot(out["max_pos"][0] - HOT_CENTRE[0],
                    out["max_pos"][1] - HOT_CENTRE[1]) < 1.5 * DX


def test_make_gif_from_paths(run, tmp_path):
    """make_gif on the PNG paths gives a GIF with one frame per path (exact count)."""
    _, _, result = run
    gif = frames.make_gif(result["frames"][:3], tmp_path / "a.gif", fps=4)
    assert iio.imread(gif, index=None).shape[0] == 3


def test_frames_and_gif_same_on_two_workers(run, tmp_path, monkeypatch):
    """Frames are drawn on worker processes in blocks of snapshots, each block with its own
    figure: the PNGs and the GIF made on two workers are byte for byte those of one process."""
    import shutil

    from taichi_sph import workers

    run_dir, _, serial = run
    other = tmp_path / "other"
    shutil.copytree(run_dir, other, ignore=shutil.ignore_patterns("frames", "*.gif"))
    monkeypatch.setattr(workers, "MIN_PER_WORKER", 1)
    result = frames.render_run(other, width=480, fps=5, workers=2)
    for a, b in zip(serial["frames"], result["frames"], strict=True):
        assert Path(a).read_bytes() == Path(b).read_bytes()
    assert Path(serial["gif"]).read_bytes() == Path(result["gif"]).read_bytes()
