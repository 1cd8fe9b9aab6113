"""Breaker analysis (analysis/breaking.py, overturning.py; viz/breaker_plots.py) on synthetic
particle sets, no simulation.

Particles sit on columns of spacing dx = 0.01 over a 1/10 beach (toe x = 0.3 m, still water
0.2 m, shoreline x = 2.3 m). Each column is filled from the bed up to a prescribed surface
with rows dx apart whose top row is dx/2 below the surface, so the kernel surface
(phi = 1/2) follows the prescribed one to well under dx/4 and is not staircased.
"""

import json
import math

import numpy as np
import pytest

from taichi_sph.analysis.breaking import analyze_breaking, gauge_height, wave_windows
from taichi_sph.analysis.overturning import detect_overturning, wet_intervals
from taichi_sph.analysis.surface import column_fraction, fluid_fraction, fluid_fraction_at
from taichi_sph.case.geometry import lattice
from taichi_sph.viz.breaker_plots import (
    cases_from_runs,
    classification_chart,
    indices_plot,
    write_table,
)
from taichi_sph.waves.theory import deep_water_wavelength, wavelength

DX = 0.01
H = 1.3 * DX
SWL, TOE, M = 0.2, 0.3, 0.1
X_SHORE = TOE + SWL / M  # 2.3 m
K = 2 * math.pi / 0.8  # wavenumber of the synthetic waves [1/m]
T = 0.8
# wave-height envelope: a tent peaking at X_P (h = 0.0995 m), steeper on the shoreward side
X_P, A_P, S_SEA, S_SHORE, A_MIN = 1.305, 0.04, 0.03, 0.25, 0.003
X_C = X_P + 0.05  # crest of the overturning wave (incipient break point)
X_TIP_COL = X_C + 0.06  # last column of the jet's tongue; its edge is dx/2 further
T0, DT = 6.0, T / 8  # developed waves: 8 phases of one period from t = 6.0 s
COLS = np.arange(DX / 2, X_SHORE, DX)  # column centres; xs of the analysis fall on them


def bed(x):
    return np.maximum(0.0, (np.asarray(x, float) - TOE) * M)


def amp(x):
    x = np.asarray(x, float)
    a = np.where(x < X_P, A_P - S_SEA * (X_P - x), A_P - S_SHORE * (x - X_P))
    return np.maximum(a, A_MIN)


def column(xc, y_bottom, y_top):
    """One column of particles: rows dx apart from y_top - dx/2 down to y_bottom + dx/2."""
    ys = np.arange(y_top - DX / 2, y_bottom + DX / 2 - 1e-9, -DX)
    return np.column_stack([np.full(len(ys), xc), ys])


def build(segments_of):
    """Particles of all columns; segments_of(x) -> [(y_bottom, y_top), ...] absolute y."""
    parts = [column(xc, a, b) for xc in COLS for a, b in segments_of(xc)]
    return np.concatenate([p for p in parts if len(p)])


def periodic(j):
    """Phase j/8 of a wave eta = A(x) cos(k (x - X_P) - 2 pi j / 8) over the beach."""
    return build(lambda x: [(bed(x), SWL + amp(x) * math.cos(K * (x - X_P) - 2 * math.pi * j / 8))])


A_C = float(amp(X_C))


def front(x):
    """Seaward of the crest X_C: a wave crest at X_C, its amplitude capped at A_C (so X_C is
    the highest point and the trough seaward, at X_C - 0.4 m, is -A_C); shoreward: a low
    surface. Everywhere within the developed waves' range [-A(x), A(x)], so H(x) is kept."""
    if x <= X_C + 1e-9:
        return SWL + min(float(amp(x)), A_C) * math.cos(K * (x - X_C))
    return SWL - 0.8 * amp(x)


def overturning(x):
    """A crest at X_C with a 2-row tongue at crest level over an air gap up to X_TIP_COL."""
    segs = [(bed(x), front(x))]
    if X_C + 1e-9 < x <= X_TIP_COL + 1e-9:
        segs.append((SWL + A_C - 2 * DX, SWL + A_C))
    return segs


def touchdown(x):
    """The tongue reaches X_TIP_COL + 2 dx and two columns of water drop from it to the water
    below, closing the air pocket."""
    if X_TIP_COL + 1e-9 < x <= X_TIP_COL + 2 * DX + 1e-9:
        return [(bed(x), SWL + A_C)]
    segs = [(bed(x), front(x))]
    if X_C + 1e-9 < x <= X_TIP_COL + 1e-9:
        segs.append((SWL + A_C - 2 * DX, SWL + A_C))
    return segs


def steep_front(x):
    return [(bed(x), front(x))]


def write_run(path, snapshots, name):
    """A run directory per docs/run_directory.md: summary.json by hand + snapshots/NNNNN.npz."""
    (path / "snapshots").mkdir(parents=True)
    entries = []
    for i, (t, pos) in enumerate(snapshots):
        n = len(pos)
        np.savez(path / "snapshots" / f"{i:05d}.npz", t=np.float64(t), pos=pos,
                 vel=np.zeros((n, 2)), rho=np.full(n, 1000.0), p=np.zeros(n),
                 kind=np.zeros(n, np.int32))
        entries.append({"index": i, "t": t, "file": f"snapshots/{i:05d}.npz"})
    top = [TOE + 0.4 / M, 0.4]
    summary = {
        "format_version": 1, "case": name, "dx": DX, "h": H, "rho0": 1000.0, "c0": 14.0,
        "g": 9.81, "status": "completed", "t": snapshots[-1][0], "t_end": snapshots[-1][0],
        "domain": {"x_min": -0.1, "x_max": top[0], "y_min": -0.05, "y_max": 0.8},
        "still_water_level": SWL, "beach": {"toe": TOE, "slope": M},
        "walls": [{"name": "paddle", "points": [[0.0, 0.4], [0.0, 0.0]], "moving": True},
                  {"name": "bed and beach", "points": [[-0.06, 0.0], [TOE, 0.0], top],
                   "moving": False}],
        "snapshots": entries, "gauges": [],
        # stroke 0.058 puts the analysis grid (paddle travel + 2h + n dx) on the columns
        "wave": {"H": 0.06, "H0": 0.07, "T": T, "d": SWL, "k": 2 * math.pi / wavelength(T, SWL),
                 "L": wavelength(T, SWL), "stroke": 0.058, "m1": 1.0, "order": 2,
                 "ramp_periods": 3.0},
    }
    (path / "summary.json").write_text(json.dumps(summary, indent=1))
    return path


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """Three synthetic runs: a plunger, a spiller and still water, analysed once each."""
    base = tmp_path_factory.mktemp("breaker")
    waves = [(T0 + j * DT, periodic(j)) for j in range(8)]
    plunge = write_run(base / "plunge", waves + [(T0 + 8 * DT, build(overturning)),
                                                 (T0 + 9 * DT, build(touchdown))], "plunge")
    spill = write_run(base / "spill", waves + [(T0 + 8 * DT, build(steep_front))], "spill")
    flat = build(lambda x: [(bed(x), SWL)])
    still = write_run(base / "still", [(T0 + j * 2 * DT, flat) for j in range(5)], "still")
    return {name: (path, analyze_breaking(path))
            for name, path in (("plunge", plunge), ("spill", spill), ("still", still))}


def test_fluid_fraction_inside_and_outside():
    """phi = sum dx^2 W is the lattice's kernel sum: ~1 inside the water (the cubic-spline
    lattice sum is 1 to well under 1 %; tolerance 2 %), exactly 0 further than 2h from every
    particle, and 1/2 at y = d on the surface of a block whose top row is d - dx/2 (phi is
    symmetric about it; tolerance dx/4 as in the gauges' tests)."""
    d = 0.3
    pos = lattice(0.0, 1.0, 0.0, d, DX)
    xs = np.arange(0.2, 0.8, DX / 2)
    inside = fluid_fraction(pos, DX, H, xs, np.arange(0.05, 0.25, DX / 2))
    assert np.all(np.abs(inside - 1) < 0.02)
    far = fluid_fraction(pos, DX, H, xs, np.arange(d + 2 * H + DX, 0.5, DX / 2))
    assert np.all(far == 0)
    ys = np.arange(0.2, 0.4, DX / 20)
    col = fluid_fraction(pos, DX, H, [0.5], ys)[:, 0]
    (y0, y1), = wet_intervals(col, ys)
    assert y0 == ys[0] and abs(y1 - d) < DX / 4


def test_column_sum_equals_the_search_per_point():
    """column_fraction (each particle adds to the levels it reaches) and fluid_fraction_at (a
    k-d tree search per point) are two orders of one sum: over a disordered block, columns
    at random x with their own base levels, the two agree to round-off. column_fraction
    evaluates the kernel in float32 (surface.py): 30-50 terms of phi ~ 1 at float32's 6e-8
    give a few 1e-7 (measured 2.2e-7), so 1e-6; one particle's term left out or counted
    twice would be 1e-2 or more."""
    rng = np.random.default_rng(7)
    pos = lattice(0.0, 1.0, 0.0, 0.3, DX)
    pos = pos + rng.uniform(-0.3 * DX, 0.3 * DX, pos.shape)
    xc = rng.uniform(0.1, 0.9, 25)
    y0 = rng.uniform(0.0, 0.3, 25)
    dy, n = DX / 7, 40
    phi = column_fraction(pos, DX, H, xc, y0, dy, n)
    pts = np.column_stack([np.repeat(xc[None, :], n, 0).ravel(),
                           (y0[None, :] + dy * np.arange(n)[:, None]).ravel()])
    ref = fluid_fraction_at(pts, pos, DX, H).reshape(n, len(xc))
    assert phi.max() > 0.9 and phi.min() == 0.0  # levels inside the water and above it
    assert np.max(np.abs(phi - ref)) < 1e-6


def test_fluid_fraction_wants_even_levels():
    """The grid form takes evenly spaced levels only; others are refused with a clear error."""
    pos = lattice(0.0, 1.0, 0.0, 0.3, DX)
    with pytest.raises(ValueError, match="evenly spaced"):
        fluid_fraction(pos, DX, H, [0.5], [0.1, 0.2, 0.25])


def test_wet_intervals_bottom_up():
    """Wet runs (phi >= 1/2) of a column, bottom up, ends interpolated to phi = 1/2: a column
    water | air | tongue | air gives two intervals at the prescribed crossings (exact for a
    piecewise-linear phi)."""
    ys = np.linspace(0.0, 1.0, 101)
    phi = np.where(ys < 0.3, 1.0, 0.0) + np.where((ys > 0.55) & (ys < 0.7), 1.0, 0.0)
    out = wet_intervals(phi, ys)
    assert len(out) == 2
    assert out[0][0] == 0.0 and abs(out[0][1] - 0.295) < 1e-9
    assert abs(out[1][0] - 0.555) < 1e-9 and abs(out[1][1] - 0.695) < 1e-9
    assert wet_intervals(np.zeros(5), ys[:5]) == []


def test_steep_single_valued_front_is_not_overturning():
    """A crest whose front face drops vertically by ~4.5 dx but has no water over air is
    single-valued: no column has a wet run above an air gap, so nothing is reported. A
    detached 3 x 3 blob of spray 3 dx above the water is not a jet either (it is not
    connected to the water on the bed)."""
    pos = build(steep_front)
    win = ((X_C - 0.3, X_C + 0.3), (0.05, 0.35))
    assert detect_overturning(pos, DX, H, *win, bed=bed) is None
    blob = lattice(X_C + 0.15, X_C + 0.18, SWL + 0.03, SWL + 0.06, DX)
    assert detect_overturning(np.concatenate([pos, blob]), DX, H, *win, bed=bed) is None


def test_jet_over_air_gap_is_detected():
    """Water below a crest plus a 2-row horizontal tongue over an empty region (gap ~2.5 dx
    tall): the surface is multi-valued from just shoreward of the crest to the tongue's tip,
    whose kernel edge is at X_TIP_COL + dx/2; the reported jet tip must lie within 2 dx of it
    (grid spacing dx/2 plus the kernel's rounding of the tip), the gap must be taller than dx
    and open to the air. With the tongue bent down onto the water ahead (touchdown) the air
    pocket is closed."""
    win = ((X_C - 0.3, X_C + 0.3), (0.05, 0.35))
    r = detect_overturning(build(overturning), DX, H, *win, bed=bed)
    assert r is not None and len(r["regions"]) == 1
    assert abs(r["jet_tip_x"] - (X_TIP_COL + DX / 2)) <= 2 * DX
    assert X_C - DX <= r["x_min"] <= X_C + 2 * DX
    assert r["gap"] > DX and not r["closed"]
    assert SWL + A_C - 2 * DX < r["jet_tip_y"] < SWL + A_C
    c = detect_overturning(build(touchdown), DX, H, *win, bed=bed)
    assert c is not None and c["closed"]


def test_analyze_plunging_run(runs):
    """Synthetic plunger: developed waves whose height H(x) = 2 A(x) peaks at X_P, then a
    crest at X_C throws a jet (t = 6.8 s) that touches down (6.9 s). Both break points must
    be within 2 dx of the prescribed x (the surface is read on a dx grid; the kernel rounds
    the crest next to the jet by ~1 dx), H_b within dx/4 of the prescribed height (crest
    minus trough of the profile, or 2 A(X_P)), t_b exact (snapshot times), the type plunging
    with touchdown, and gamma_b, omega_b exactly H_b/h_b and H_b/H0 (H0 = wave.H0 = 0.07)."""
    path, br = runs["plunge"]
    inc, mh = br["incipient"], br["max_height"]
    assert inc["criterion"] == "overturning" and inc["developed"]
    assert abs(inc["x_b"] - X_C) <= 2 * DX
    assert inc["t_b"] == pytest.approx(T0 + 8 * DT)
    assert abs(inc["H_b"] - 2 * A_C) < DX / 4  # crest A_C, trough -A_C at X_C - 0.4
    assert abs(mh["x_b"] - X_P) <= 2 * DX
    assert abs(mh["H_b"] - 2 * A_P) < DX / 4
    assert mh["t_b"] == pytest.approx(T0)
    for d in (inc, mh):
        assert abs(d["h_b"] - (SWL - float(bed(d["x_b"])))) < 1e-9
        assert d["gamma_b"] == pytest.approx(d["H_b"] / d["h_b"], rel=1e-12)
        assert d["omega_b"] == pytest.approx(d["H_b"] / 0.07, rel=1e-12)
    assert br["type_observed"] == "plunging"
    assert br["evidence"]["touchdown"] and br["evidence"]["t_touchdown"] == pytest.approx(6.9)
    assert br["evidence"]["second_jet"] is None  # no snapshot after the touchdown
    L0 = deep_water_wavelength(T)
    assert br["xi0"] == pytest.approx(M / math.sqrt(0.07 / L0))
    assert br["type_predicted"] == "spilling"  # xi0 = 0.378 < 0.5
    # the gauge at X_C: its crest is the jet's A_C, its trough the lowest of the eight phases
    # before (the trough that precedes the crest), read from the profiles within dx/4
    trough = min(A_C * math.cos(K * (X_C - X_P) - 2 * math.pi * j / 8) for j in range(8))
    assert abs(inc["H_b_gauge"] - (A_C - trough)) < DX / 4
    assert inc["gamma_b_gauge"] == pytest.approx(inc["H_b_gauge"] / inc["h_b"], rel=1e-12)
    assert inc["omega_b_gauge"] == pytest.approx(inc["H_b_gauge"] / 0.07, rel=1e-12)
    waves = br["incipient_waves"]  # one jet, one wave: its break point is the incipient one
    assert waves["n"] == 1
    assert waves["per_wave"][0] == {k: inc[k] for k in waves["per_wave"][0]}
    assert waves["mean"]["gamma_b"] == inc["gamma_b"] and waves["std"]["gamma_b"] == 0.0
    assert waves["median"]["omega_b"] == inc["omega_b"]
    # the result is in summary.json
    saved = json.loads((path / "summary.json").read_text())["breaker"]
    assert saved["incipient"]["x_b"] == inc["x_b"] and saved["figures_use"] == "incipient"


def test_analysis_is_the_same_on_two_workers(runs, monkeypatch, tmp_path):
    """The surface profiles are read on worker processes in blocks of snapshots; the plunging
    run analysed on two workers (one snapshot a worker at least) gives the one-process
    breaker block exactly (each snapshot's computation is the same; only its process is not)."""
    import shutil

    from taichi_sph import workers

    path, serial = runs["plunge"]
    copy = tmp_path / "plunge"
    shutil.copytree(path, copy)
    monkeypatch.setattr(workers, "MIN_PER_WORKER", 1)
    assert analyze_breaking(copy, workers=2) == serial


def test_analyze_spilling_run(runs):
    """Synthetic spiller: the same waves, then a crest at X_C whose front face is vertical
    but not overturned. No overturn is seen, so the incipient point falls back to the steep
    face (> 60 deg): x_b within 2 dx of X_C; the max-height point is still X_P; the type is
    spilling (breaking without a jet)."""
    _, br = runs["spill"]
    assert br["incipient"]["criterion"] == "steep_face"
    assert abs(br["incipient"]["x_b"] - X_C) <= 2 * DX
    assert abs(br["max_height"]["x_b"] - X_P) <= 2 * DX
    assert br["type_observed"] == "spilling"
    assert br["evidence"]["overturn_events"] == 0


def test_analyze_still_water_breaks_nothing(runs):
    """Still water: no height, no steep face, no overturn. Every break-point value is null
    and the type is none; xi0 and the predicted type (geometry and wave only) stay."""
    path, br = runs["still"]
    assert br["type_observed"] == "none"
    for d in ("incipient", "vertical_face", "max_height"):
        assert all(v is None for v in br[d].values())
    assert br["xi0"] is not None
    assert json.loads((path / "summary.json").read_text())["breaker"]["type_observed"] == "none"


def test_plots_and_table(runs, tmp_path):
    """The classification chart and the indices figure write non-empty PNGs for the synthetic
    runs plus the paper's three cases (Table 1, at the Munk/Weggel values), and the table
    has one row per run with the per-definition columns."""
    rows = cases_from_runs([p for p, _ in runs.values()])
    assert [r["name"] for r in rows] == ["plunge", "spill", "still"]
    assert rows[0]["incipient_x_b"] == runs["plunge"][1]["incipient"]["x_b"]
    L0 = deep_water_wavelength(T)
    paper = []
    for name, m, H0 in (("case 1", 0.2, 0.06), ("case 2", 0.2, 0.10), ("case 3", 0.1, 0.08)):
        Hb = 1 / (3.3 * (H0 / L0) ** (1 / 3)) * H0
        paper.append({"name": name, "slope": m, "T": T, "H0_over_L0": H0 / L0,
                      "type_observed": "plunging" if m > 0.15 else "spilling",
                      "incipient_H_b": Hb, "incipient_gamma_b": 0.9, "incipient_omega_b": Hb / H0,
                      "max_height_H_b": 1.1 * Hb, "max_height_gamma_b": 1.0,
                      "max_height_omega_b": 1.1 * Hb / H0})
    png1 = classification_chart(rows + paper, tmp_path / "fig3.png")
    png2 = indices_plot(rows + paper, tmp_path / "fig9_10.png")
    for p in (png1, png2):
        assert p.stat().st_size > 10_000 and p.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    csv = write_table(rows, tmp_path / "breakers.csv").read_text().splitlines()
    assert len(csv) == 4 and "incipient_gamma_b" in csv[0] and "max_height_x_b" in csv[0]


def test_splash_up_and_second_jet():
    """After a touchdown at x = 1.40 m, t = 7.0 s: the splash-up is the highest surface within
    half a local wavelength of the touchdown point in the next half period (here a bump of
    6 cm at 1.45 m, 7.1 s, not the higher one at 1.0 m, out of reach, nor the one 0.5 T
    later), and the second jet is the first overturn after the touchdown that starts
    shoreward of the first jet's tip with an overhang of at least half jet_min_extent (the
    one at 1.5 m, 7.2 s; not the short one before it, nor one seaward of the tip)."""
    xs = np.arange(1.0, 2.0, DX)
    ts = np.round(np.arange(6.5, 7.8, 0.1), 10)
    eta = np.zeros((len(ts), len(xs)))
    eta[list(ts).index(7.1), np.argmin(abs(xs - 1.45))] = 0.06
    eta[list(ts).index(7.1), 0] = 0.09  # 0.4 m seaward of the touchdown: beyond half a wavelength
    eta[list(ts).index(7.6), np.argmin(abs(xs - 1.42))] = 0.08  # more than half a period later
    prof = {"xs": xs, "t": ts, "eta": eta, "depth": np.full(len(xs), 0.05)}

    def region(x_min, extent, closed=False):
        return {"x_min": x_min, "jet_tip_x": x_min + extent, "extent": extent, "closed": closed}

    first = region(1.3, 0.1, closed=True)
    i = list(ts).index
    events = [(i(7.0), first, 0, 0, True),
              (i(7.1), region(1.45, 0.005), 0, 0, True),   # too short
              (i(7.1), region(1.35, 0.03), 0, 0, True),    # seaward of the first tip
              (i(7.2), region(1.5, 0.02), 0, 0, True)]
    from taichi_sph.analysis.breaking import _after_touchdown

    splash, second = _after_touchdown(prof, events, (i(7.0), first), T, DX, jet_min=0.03)
    assert splash == {"t": 7.1, "x": pytest.approx(1.45), "eta": 0.06}
    assert second == {"t": 7.2, "x": 1.5, "extent": 0.02, "closed": False}


def test_overturn_must_hang_from_a_crest():
    """Two overhangs on waves of breaking size in 5 cm of water (H/h 1.0 and 0.6): one under
    a crest 3.5 cm above still water on a 5 cm wave (crest 0.7 H up, as a wave about to
    break), one under a 'crest' 0.8 cm up on a 3 cm rise (0.27 H: foam in a trough or on a
    bore's back, as case3_fine showed). Only the first is a breaking event (CREST_MIN = 0.5)."""
    from taichi_sph.analysis.breaking import _overturn_events

    xs = np.arange(1.0, 2.0, DX)

    def surface(crest, trough):  # a crest at 1.6 m, the trough seaward, still water shoreward
        g = np.exp(-((xs - 1.6) / 0.08) ** 2)
        return np.where(xs <= 1.6, trough + (crest - trough) * g, crest * g)

    region = {"x_min": 1.62, "jet_tip_x": 1.65, "extent": 0.03, "gap": 0.01, "closed": False}
    prof = {"xs": xs, "t": np.array([7.0, 7.1]), "depth": np.full(len(xs), 0.05),
            "eta": np.array([surface(0.035, -0.015), surface(0.008, -0.022)]),
            "overturn": [{"regions": [region]}, {"regions": [region]}]}
    events = _overturn_events(prof, np.full(len(xs), 6.0), 7.1, T, DX)
    assert [e[0] for e in events] == [0]


def test_wave_windows_find_each_waves_first_overturn():
    """A regular train breaks once a period: overturn events of four waves of period T = 0.8 s
    that break 0.05 s early or late (the jitter a break point has) and stay overturned for
    0.35 s, snapshots every 0.025 s, and one wave with no overturn at all: one window per
    wave that overturned, its first event that wave's incipient break, nothing for the one
    that did not. Exact: integer bookkeeping."""
    T, dt = 0.8, 0.025
    starts = [8.0, 8.85, 9.57, 11.2 - 0.04]  # the wave at 10.4 s does not overturn
    times, first = [], []
    for t0 in starts:
        first.append(len(times))
        times += [t0 + dt * k for k in range(15)]  # 0.35 s of overturn
    windows = wave_windows(times, T)
    assert [w[0] for w in windows] == first
    assert sum(len(w) for w in windows) == len(times)
    assert wave_windows([], T) == []


def test_gauge_height_is_crest_less_the_trough_before_it():
    """A wave gauge's height (analysis/breaking.gauge_height) on analytic records sampled at
    T/40, as the beach runs' snapshots are. A linear progressive wave of height H reads H within
    the sampling's own error (the nearest samples to crest and trough sit at most T/80 off:
    H (1 - cos(pi / 40)) / 2 = 0.15 % of H). In a train whose amplitude grows in time the
    height of the wave whose crest passes at t_b is that crest less the trough before it (the
    zero-down-crossing wave, a(t_b) + a(t_b - T/2)), not the one after; between two columns the
    record is interpolated linearly. A record that starts less than a period before t_b, or a
    gauge dry all that period, reads None."""
    T, Hw, k = 0.8, 0.06, 2 * math.pi / 1.2
    omega = 2 * math.pi / T
    ts = np.arange(0.0, 6.0 + 1e-9, T / 40)
    xs = np.arange(0.0, 2.0 + 1e-9, 0.01)
    x_b = 1.004  # between two columns
    t_b = (k * x_b) / omega + 4 * T  # a crest passes x_b then
    eta = 0.5 * Hw * np.cos(k * xs[None, :] - omega * ts[:, None])
    H, crest, trough = gauge_height(xs, ts, eta, x_b, t_b, T)
    assert abs(H - Hw) <= 0.5 * Hw * (1 - math.cos(math.pi / 40)) + 1e-4
    assert crest == pytest.approx(Hw / 2, abs=1e-4) and trough == pytest.approx(-Hw / 2, abs=1e-4)

    def a(t):  # amplitude growing by 40 % a period, a wave that shoals as it passes
        return 0.02 * (1 + 0.5 * t / T)

    grow = a(ts)[:, None] * np.cos(k * xs[None, :] - omega * ts[:, None])
    H, _, trough = gauge_height(xs, ts, grow, x_b, t_b, T)
    before, after = a(t_b) + a(t_b - T / 2), a(t_b) + a(t_b + T / 2)
    assert abs(H - before) < 0.01 * before and abs(H - after) > 0.05 * after

    assert gauge_height(xs, ts, eta, x_b, 0.5 * T, T) is None  # less than a period recorded
    dry = eta.copy()
    dry[:, 90:110] = np.nan
    assert gauge_height(xs, ts, dry, x_b, t_b, T) is None
