"""The waves' energy along a flume (analysis/wave_energy.py) on synthetic run directories whose
particles carry an exact linear progressive wave: its energy must come out as its height.

The wave: H = 0.02 m (k a = 0.064), T = 0.8 s, d = 0.4 m, in a 3 m flume filled with a square
lattice of spacing 0.01 m up to the wave's surface, each particle moving with the wave's linear
velocity field (docs/references.md 1.2), snapshots every T/8 over two periods of developed
waves. A linear wave holds rho g H^2 / 16 of potential and as much kinetic energy per metre
(docs/references.md 1.9). What separates the particles' sums from that: the water between
still water and the surface, whose energy averages out at third order and leaves terms of
relative size (k a)^2 = 0.4 %; the lattice's sampling of u^2, (k dx)^2 / 24 = 2e-4; the
surface read from the kernel sum, whose width smooths the crests and troughs a little. Measured:
the kinetic half 0.16 % high, the potential half 0.4 % low. So 1 % on the energy heights.
The energy flux of the same wave is E c_g (docs/references.md 1.9); the water above still
water adds to the particles' sum at fourth order, relative size (k a)^2 times the depth
factors: measured, the flux height 0.44 % high. So 1 % on it too.
"""

import math

import numpy as np
import pytest

from taichi_sph.analysis.wave_energy import analyze_wave_energy
from taichi_sph.rundir import RunDir
from taichi_sph.viz.energy_plot import plot_energy
from taichi_sph.waves.theory import angular_frequency, group_velocity, wavelength, wavenumber

H, T, D = 0.02, 0.8, 0.4
DX, LENGTH = 0.01, 3.0
K, SIGMA = wavenumber(T, D), angular_frequency(T)
TIMES = np.round(np.arange(7.2, 8.8 - 1e-9, T / 8), 10)  # two periods of developed waves
POWER = 5.0  # the paddle's constant power in the synthetic paddle.csv [W/m]


def state(t, beta):
    """Particles under eta = a(x) cos(kx - sigma t), a(x) = (H/2) exp(-beta x), with the
    wave's linear velocities and pressure, hydrostatic plus the dynamic rho g a cosh ky /
    cosh kd cos(kx - sigma t) (a(x) varies slowly: the local linear field), over a row of wall
    particles below the bed."""
    xs = np.arange(DX / 2, LENGTH, DX)
    a = 0.5 * H * np.exp(-beta * xs)
    eta = a * np.cos(K * xs - SIGMA * t)
    pos = [(x, y) for x, top in zip(xs, D + eta) for y in np.arange(top - DX / 2, 0.0, -DX)]
    pos = np.array(pos)
    amp = 0.5 * H * np.exp(-beta * pos[:, 0]) * SIGMA / math.sinh(K * D)
    phase = K * pos[:, 0] - SIGMA * t
    vel = np.column_stack([amp * np.cosh(K * pos[:, 1]) * np.cos(phase),
                           amp * np.sinh(K * pos[:, 1]) * np.sin(phase)])
    p = 1000.0 * 9.81 * (D - pos[:, 1] + amp * math.tanh(K * D) / SIGMA * np.cosh(K * pos[:, 1])
                         * np.cos(phase))
    wall = np.column_stack([xs, np.full(len(xs), -DX / 2)])
    n = len(pos)
    return {"pos": np.vstack([pos, wall]), "vel": np.vstack([vel, np.zeros_like(wall)]),
            "rho": np.full(n + len(xs), 1000.0), "p": np.r_[p, np.zeros(len(xs))],
            "kind": np.r_[np.zeros(n, int), np.ones(len(xs), int)]}


def make_run(path, beta=0.0):
    rd = RunDir(path)
    rd.create()
    snaps = [{"index": i, "t": float(t), "file": rd.write_snapshot(i, t, state(t, beta))}
             for i, t in enumerate(TIMES)]
    rd.write_summary({
        "case": "synthetic", "dx": DX, "h": 2.5 * DX, "rho0": 1000.0, "g": 9.81,
        "t": float(TIMES[-1]), "status": "completed", "still_water_level": D, "beach": None,
        "walls": [], "domain": {"x_min": -0.05, "x_max": 20.0, "y_min": -0.05, "y_max": 0.6},
        "snapshots": snaps, "gauges": [],
        "wave": {"H": H, "T": T, "d": D, "k": K, "L": wavelength(T, D), "ramp_periods": 3.0}})
    t = np.round(np.arange(0.0, 8.9, 0.01), 10)
    np.savetxt(path / "paddle.csv", np.column_stack([t, 0 * t, 0 * t + 0.01, 0 * t + POWER / 0.01]),
               fmt="%.6f", delimiter=",", header="t,X,U,F", comments="")
    return rd


@pytest.fixture(scope="module")
def steady(tmp_path_factory):
    path = tmp_path_factory.mktemp("energy")
    make_run(path)
    return path, analyze_wave_energy(path, workers=1)


def test_linear_wave_energy_is_its_height(steady):
    """Over each whole period every developed bin's energy height is H, its kinetic and
    potential halves each alone too (equipartition), and so is the height its energy flux
    carries (flux = E c_g), within 1 % (module docstring); bins the developed train has not
    reached yet (developed_start) are left out."""
    _, block = steady
    assert [p["t"] for p in block["periods"]] == [pytest.approx([7.2, 8.0]),
                                                  pytest.approx([8.0, 8.8])]
    first = block["periods"][0]
    counted = [i for i, v in enumerate(first["H_E"]) if v is not None]
    x_front = (7.2 - 5 * T) * 0.655  # developed waves reach about 2.1 m at 7.2 s
    assert block["bin_edges"][counted[-1] + 1] == pytest.approx(x_front, abs=0.25)
    for name in ("H_E", "H_KE", "H_PE", "H_F"):
        values = [v for p in block["periods"] for v in p[name] if v is not None]
        assert np.allclose(values, 1.0, atol=0.01), (name, values)
    assert abs(block["decay_per_m"]) < 0.01
    # beside them, what linear wavemaker theory puts in each bin for the target stroke: the
    # paddle's evanescent modes in the first bins, the wave alone from 0.8 m on (1e-3)
    lin = np.array(block["H_E_linear"])
    centres = np.array(block["bin_centres"])
    assert len(lin) == len(centres) and lin[0] > 1.05
    assert np.allclose(lin[centres > 0.8], 1.0, atol=1e-3)


def test_budget_is_the_paddles_work_less_the_waves_energy(steady):
    """The paddle's work at mid-period is the integral of F U (here POWER t), and the lost
    fraction 1 - E / W holds the waves' energy in the flume: rho g H^2 / 8 over its 3 m
    within 2 % (measured 0.7 % high: the surface within 2h of the flume's open end, where the
    kernel sum has no ghosts, reads low, as next to a paddle)."""
    path, block = steady
    b = block["budget"]
    assert b["paddle_work"] == pytest.approx([POWER * t for t in b["t"]], rel=1e-6)
    E = 1000.0 * 9.81 * H**2 / 8 * LENGTH
    assert b["wave_energy"] == pytest.approx([E] * len(b["t"]), rel=0.02)
    assert b["lost_fraction"][0] == pytest.approx(1 - b["wave_energy"][0] / (POWER * b["t"][0]),
                                                  rel=1e-12)
    assert plot_energy(path).stat().st_size > 0


def test_decay_along_the_flume(tmp_path):
    """A wave whose amplitude falls as exp(-0.05 x) loses 0.05 of its energy height per metre
    from 1 m on, and of its flux height too (an undamped wave gives 4e-8 1/m: its bins' errors
    are all alike; 5e-3 allowed against the 2-5e-2 1/m the flume runs lose). The stretch's
    budget: a steady wave gains nothing from one whole period to the next, while the flux in
    at its start less the flux out at its end, E c_g (exp(-2 beta x_a) - exp(-2 beta x_b)), is
    what a real flume would have dissipated there; within 3 % (measured 1.5 % high: the flux
    height's 0.44 %, twice, and the bins' means of the exponential)."""
    make_run(tmp_path, beta=0.05)
    block = analyze_wave_energy(tmp_path, workers=1)
    assert block["decay_per_m"] == pytest.approx(0.05, abs=5e-3)
    assert block["flux_decay_per_m"] == pytest.approx(0.05, abs=5e-3)
    stretch = block["stretch"]
    (x_a, x_b), (t0, t1) = stretch["x"], (stretch["t"][0], stretch["t"][-1])
    assert x_a == pytest.approx(1.0, abs=0.125) and t1 - t0 == pytest.approx(T)
    flux = 1000.0 * 9.81 * H**2 / 8 * group_velocity(T, D)
    assert stretch["net_inflow"][-1] == pytest.approx(
        flux * (math.exp(-0.1 * x_a) - math.exp(-0.1 * x_b)) * (t1 - t0), rel=0.03)
    assert abs(stretch["gained"][-1]) < 1e-3 * stretch["net_inflow"][-1]
