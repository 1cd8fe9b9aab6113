"""The velocity-field analysis (analysis/velocity_field.py) on synthetic particles moving with
a known linear wave: it must give back the wave's amplitude and the particles' noise."""

import math

import numpy as np
import pytest

from taichi_sph.analysis.velocity_field import analyze_velocity_field, fit_orbital_velocity
from taichi_sph.rundir import RunDir
from taichi_sph.waves.theory import angular_frequency, wavelength, wavenumber

H, T, D, DX = 0.08, 0.8, 0.4, 0.02
K, SIGMA = wavenumber(T, D), angular_frequency(T)
U_ORB = 0.5 * H * SIGMA / math.tanh(K * D)  # orbital velocity amplitude at the surface
WAVE = {"H": H, "T": T, "d": D, "k": K, "L": wavelength(T, D), "stroke": 0.043,
        "m1": 1.8593, "order": 2, "ramp_periods": 3.0}


def velocities(x, y, t, a, phi):
    theta = K * x - SIGMA * t + phi
    return (a * SIGMA * np.cosh(K * y) / np.sinh(K * D) * np.cos(theta),
            a * SIGMA * np.sinh(K * y) / np.sinh(K * D) * np.sin(theta))


def make_run(path, a, phi, noise, times, seed=3):
    """Fluid particles on a lattice (0 < x < 4 m, under still water at d) with the velocity
    field of a linear wave of amplitude a and phase phi, plus Gaussian noise of standard
    deviation ``noise`` in each component; positions are not moved (the fit takes them as
    they are)."""
    rng = np.random.default_rng(seed)
    X, Y = np.meshgrid(np.arange(DX / 2, 4.0, DX), np.arange(DX / 2, D, DX))
    pos = np.column_stack([X.ravel(), Y.ravel()])
    rd = RunDir(path)
    rd.create()
    snaps = []
    for i, t in enumerate(times):
        u, v = velocities(pos[:, 0], pos[:, 1], t, a, phi)
        vel = np.column_stack([u, v]) + noise * rng.standard_normal((len(pos), 2))
        state = {"pos": pos, "vel": vel, "rho": np.full(len(pos), 1000.0),
                 "p": np.zeros(len(pos)), "kind": np.zeros(len(pos), int)}
        snaps.append({"index": i, "t": t, "file": rd.write_snapshot(i, t, state)})
    rd.write_summary({"case": "synthetic", "dx": DX, "h": 1.3 * DX, "still_water_level": D,
                      "beach": None, "walls": [], "gauges": [], "wave": WAVE,
                      "domain": {"x_min": 0.0, "x_max": 30.0, "y_min": 0.0, "y_max": 0.6},
                      "snapshots": snaps})
    return rd


def test_fit_recovers_a_noise_free_wave():
    """Noise-free velocities of a wave of amplitude 0.03 m and phase 0.7 rad: the fit gives
    them back to round-off (1e-10) and a zero residual."""
    rng = np.random.default_rng(0)
    x, y, t = rng.uniform(0, 2, 500), rng.uniform(0, 0.3, 500), rng.uniform(0, 5, 500)
    u, v = velocities(x, y, t, 0.03, 0.7)
    a, phi, rms = fit_orbital_velocity(x, y, t, u, v, K, SIGMA, D)
    assert a == pytest.approx(0.03, rel=1e-10) and phi == pytest.approx(0.7, abs=1e-10)
    assert rms < 1e-12


def test_analysis_gives_amplitude_and_noise(tmp_path):
    """Snapshots every 0.1 s of a wave of 0.9 of the target amplitude with velocity noise of
    standard deviation 0.01 m/s per component. Per 1-m window: the amplitude ratio is 0.9
    within 0.005 (the least-squares error of ~10^4-10^5 samples is ~1e-4 of it), and the noise
    is the rms of the 2D noise vector, sqrt(2) 0.01 m/s, over the orbital velocity amplitude
    U = (H/2) sigma coth(kd), within 3 % (its sampling error is under 1 %). The windows run
    from developed waves at their far end (ramp + x / c_g + 2 T) to the last snapshot."""
    times = np.round(np.arange(4.0, 12.01, 0.1), 10)
    make_run(tmp_path, 0.9 * H / 2, 0.3, 0.01, times)
    out = analyze_velocity_field(tmp_path, windows=[(1.0, 2.0), (2.0, 3.0)])
    for key in ("1-2 m", "2-3 m"):
        w = out[key]
        assert w["amplitude_ratio"] == pytest.approx(0.9, abs=0.005), key
        assert w["noise"] == pytest.approx(math.sqrt(2) * 0.01 / U_ORB, rel=0.03), key
        assert w["n_snapshots"] >= 4 and w["t"][1] == pytest.approx(12.0)


def test_window_without_developed_waves(tmp_path):
    """Before developed waves reach the far end of a window there is nothing to fit."""
    make_run(tmp_path, H / 2, 0.0, 0.0, [5.0, 5.1, 5.2, 5.3, 5.4])
    out = analyze_velocity_field(tmp_path, windows=[(2.0, 3.0)])
    assert "note" in out["2-3 m"] and "amplitude" not in out["2-3 m"]


def test_disorder_of_the_lattice():
    """The arrangement measure: on the square lattice every particle's nearest neighbour is dx
    away (nn_spread 0, to round-off 1e-9). Moving the odd columns of the odd rows 0.1 dx
    towards their left neighbours pairs those rows' particles 0.9 dx apart while the even rows
    keep 1 dx: half at 0.9, half at 1.0, so nn_spread = 0.05 / 0.95 exactly."""
    from taichi_sph.analysis.velocity_field import nearest_neighbour_distances

    col, row = np.meshgrid(np.arange(40), np.arange(20))
    lattice = np.column_stack([col.ravel() * DX, row.ravel() * DX])
    nn = nearest_neighbour_distances(lattice, lattice) / DX
    assert np.abs(nn - 1).max() < 1e-9
    moved = lattice.copy()
    moved[((col % 2 == 1) & (row % 2 == 1)).ravel(), 0] -= 0.1 * DX
    nn = nearest_neighbour_distances(moved, moved) / DX
    assert nn.min() == pytest.approx(0.9, rel=1e-9)
    assert nn.std() / nn.mean() == pytest.approx(0.05 / 0.95, rel=1e-9)
