"""The waves' energy along a flume, from the snapshots: where the paddle's work goes.

The gauges give the wave's height at nine places; the energy gives it everywhere, from the
whole water column. In bins of x about a quarter wavelength wide (a whole number of dx, so
that a lattice puts the same number of particle columns in each), from 2h beyond the
paddle's furthest position on, each snapshot gives

* the kinetic energy per metre of flume, KE = sum over the bin's fluid particles of
  m |u|^2 / 2, divided by the bin's width (m = rho0 times the still water's area over the
  number of fluid particles: every particle has the same mass in a flume without beach);
* the waves' potential energy per metre, PE = rho0 g eta^2 / 2 averaged over the bin, eta
  the free surface above still water (``stokes.surface_profile``).

A linear wave carries as much of one as of the other, E = KE + PE = rho g H^2 / 8 per metre
averaged over a period (docs/references.md 1.9), so over each whole period the bin's "energy
height" H_E = sqrt(8 <KE + PE> / (rho g)) is the height of the wave that carries that
energy; its fall along x is the loss, its fall at one x over time a flume that changes. The
same height from each half alone (H_KE from 2 KE, H_PE from 2 PE) tells a velocity field
that has lost energy from a surface that has not. A bin counts where waves are developed and
unreflected over the whole period (``stokes.developed_start``,
``stokes.reflection_free_end``).

The energy flux through the same bins tells a loss from energy that stays where it is. The
mean flux of a wave, F = < int (p + rho g z + rho |u|^2 / 2) u dz >, z up from still water
(docs/references.md 1.9), is the same at every x of a flume in a steady state unless energy
is dissipated between: the paddle's evanescent modes change the energy a bin holds, not the
flux through it. Each snapshot gives the bin's mean of the integrand, the sum over its fluid
particles of V (p + rho0 g (y - swl) + rho |u|^2 / 2) u_x over the bin's width, V = m / rho;
over a whole period the "flux height" H_F = sqrt(8 <F> / (rho g c_g)) is the height of the
linear wave that carries it. (The added constant of the reference level drops out where no
mass flows through the bin over the period, as in a closed flume; the elastic energy the
weak compressibility carries is left out, of relative size g H / c0^2, 2e-3 in the Stokes
case.)

The budget: the paddle's work W(t) = int F U dt (paddle.csv), taken at whole periods where
its hydrostatic part (F0 times a displacement that comes back) and the water's elastic
energy average out, against the waves' energy in the whole flume (every particle's KE, PE
along the whole surface); until the first waves reach the damping zone, at x_damping / c_g,
what the paddle gave and the waves do not hold, W - E, was dissipated. F is summed from the
pressures of the particles next to the paddle (surface.wall_force, recorded by run/loop.py),
so W is only as good as that sum: a loss fraction of a few per cent is at the size of its
error.
"""

from __future__ import annotations

import math
from functools import partial
from pathlib import Path

import numpy as np

from ..rundir import RunDir, load_snapshot, load_summary, read_gauges
from ..sph.kinds import Kind
from ..waves.theory import group_velocity, piston_energy_heights, wavelength
from ..workers import map_blocks
from .stokes import decay_per_metre, developed_start, reflection_free_end, surface_profile

BINS_PER_WAVELENGTH = 4
STRETCH = (1.0, 3.0)  #: the stretch whose energy budget is kept [m]: the gauges' 1-3 m
MIN_SNAPSHOTS_PER_PERIOD = 4  #: fewer snapshots than this in a period: no period mean


def _snapshot_energies(entries, *, summary, edges, m) -> list:
    """For each snapshot entry: (t, KE per metre, PE per metre and energy flux [W/m] in each
    bin, KE and PE of the whole flume [J/m])."""
    rho0, g = float(summary["rho0"]), float(summary["g"])
    swl = float(summary["still_water_level"])
    out = []
    for e in entries:
        snap = load_snapshot(e["path"])
        fluid = snap["kind"] == Kind.FLUID
        (x, y), u = snap["pos"][fluid].T, snap["vel"][fluid]
        rho, p = snap["rho"][fluid], snap["p"][fluid]
        u2 = (u ** 2).sum(axis=1)
        ke_i = 0.5 * m * u2
        flux_i = m / rho * (p + rho0 * g * (y - swl) + 0.5 * rho * u2) * u[:, 0]
        xs, eta, _ = surface_profile(snap, summary)
        wet = np.isfinite(eta)
        pe_i = 0.5 * rho0 * g * eta[wet] ** 2
        pe_sum, n = np.histogram(xs[wet], edges, weights=pe_i)[0], np.histogram(xs[wet], edges)[0]
        out.append((float(snap["t"]), np.histogram(x, edges, weights=ke_i)[0] / np.diff(edges),
                    np.where(n > 0, pe_sum / np.maximum(n, 1), 0.0),
                    np.histogram(x, edges, weights=flux_i)[0] / np.diff(edges),
                    float(ke_i.sum()), float(pe_i.sum() * (xs[1] - xs[0]))))
    return out


def analyze_wave_energy(run_dir, workers: int | None = None) -> dict:
    """The energy heights along a flume without beach per whole period, and the paddle's
    work against the waves' energy; writes summary["wave_energy"] and returns it:
    {bin_edges [m], bin_centres [m], H_E_linear [per bin: linear wavemaker theory's, the
    evanescent modes included], periods: [{t: [t0, t1], H_E, H_KE, H_PE, H_F: [ratio to H per
    bin, None where not developed or reflected]}], budget: {t, paddle_work, wave_energy [J/m],
    lost_fraction, valid_until [s]}, decay_per_m: -d ln H_E / dx from 1 m on, flux_decay_per_m:
    -d ln H_F / dx from 1 m on, stretch: {x [m], t [s], gained, net_inflow [J/m],
    valid_until [s]} (_stretch_budget)} or {note}."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    wave = summary["wave"]
    T, d, H = float(wave["T"]), float(wave["d"]), float(wave["H"])
    rho0, g = float(summary["rho0"]), float(summary["g"])
    entries = RunDir(run_dir).snapshot_entries(summary)
    if not entries:
        return _store(run_dir, {"note": "no snapshots"})
    first = load_snapshot(entries[0]["path"])
    x0 = first["pos"][first["kind"] == Kind.FLUID, 0]
    dx = float(summary["dx"])
    m = rho0 * float(summary["still_water_level"]) * (x0.max() - x0.min() + dx) / len(x0)
    x_end = (summary.get("absorber") or {}).get("start") or float(x0.max())
    # bins a whole number of particle columns wide, from where the kernel no longer reaches
    # the paddle (the snapshots hold no ghosts: within 2h of it the surface reads low)
    width = max(1, round(wavelength(T, d) / BINS_PER_WAVELENGTH / dx)) * dx
    x_first = math.ceil((0.5 * float(wave.get("stroke", 0.0)) + 2 * float(summary["h"])) / dx) * dx
    edges = np.arange(x_first, float(x_end) + 1e-9, width)
    rows = map_blocks(partial(_snapshot_energies, summary=summary, edges=edges, m=m), entries,
                      workers)
    t = np.array([r[0] for r in rows])
    ke, pe, flux = (np.array([r[i] for r in rows]) for i in (1, 2, 3))
    energy = np.array([r[4] + r[5] for r in rows])  # the whole flume's
    centres = 0.5 * (edges[:-1] + edges[1:])
    developed = np.array([developed_start(x, wave) for x in edges[1:]])
    reflected = np.array([reflection_free_end(x, summary) for x in edges[1:]])

    def height(energy):  # the height of a linear wave carrying this energy per metre
        return np.sqrt(8.0 * np.maximum(energy, 0.0) / (rho0 * g)) / H

    c_g = group_velocity(T, d)

    periods, budget = [], {"t": [], "paddle_work": [], "wave_energy": []}
    t_paddle, _, paddle = read_gauges(run_dir / "paddle.csv")
    power = paddle[:, 2] * paddle[:, 1]  # F U
    work = np.concatenate([[0.0], np.cumsum(0.5 * (power[1:] + power[:-1]) * np.diff(t_paddle))])
    for n in range(int(t[-1] / T) + 1):
        t0, t1 = n * T, (n + 1) * T
        sel = (t >= t0 - 1e-9) & (t < t1 - 1e-9)
        ts = t[sel]
        if len(ts) < MIN_SNAPSHOTS_PER_PERIOD \
                or ts[-1] + (ts[-1] - ts[0]) / (len(ts) - 1) < t1 - 1e-6:
            continue  # too few snapshots, or they stop before the period's end
        KE, PE, F = ke[sel].mean(axis=0), pe[sel].mean(axis=0), flux[sel].mean(axis=0)
        ok = (developed <= t0 + 1e-9) & (reflected >= t1 - 1e-9)
        if ok.any():
            periods.append({"t": [t0, t1], **{
                name: [float(v) if o else None for v, o in zip(height(e), ok)]
                for name, e in (("H_E", KE + PE), ("H_KE", 2 * KE), ("H_PE", 2 * PE),
                                ("H_F", F / c_g))}})
        tm = 0.5 * (t0 + t1)
        budget["t"].append(tm)
        budget["paddle_work"].append(float(np.interp(tm, t_paddle, work)))
        budget["wave_energy"].append(float(energy[sel].mean()))
    budget["lost_fraction"] = [1.0 - e / w if w > 0 else None
                               for w, e in zip(budget["paddle_work"], budget["wave_energy"])]
    budget["valid_until"] = float(x_end) / c_g
    block = {"bin_edges": edges.tolist(), "bin_centres": centres.tolist(),
             "H_E_linear": _linear_energy_heights(edges, T, d), "periods": periods,
             "decay_per_m": _decay_per_m(centres, periods),
             "flux_decay_per_m": _decay_per_m(centres, periods, "H_F"), "budget": budget,
             "stretch": _stretch_budget(t, ke + pe, flux, centres, T, float(x_end), summary)}
    return _store(run_dir, block)


def _stretch_budget(t, energy, flux, centres, T, x_end, summary) -> dict:
    """The energy budget of the stretch of flume between the bin centres nearest STRETCH
    (its end no further than x_end, where the bins stop): what it gained since the first
    snapshot (its bins' energy, the end bins counted half) against the time integral of the
    flux in at its start less the flux out at its end, at every whole period while no
    reflection is back at its end. In an exact flume the two
    differ by what was dissipated between; where the gain exceeds the net inflow, or falls
    short of it by more than the decay of the energy heights accounts for, the energy and
    the flux do not measure the same wave."""
    a = int(np.argmin(abs(centres - STRETCH[0])))
    b = int(np.argmin(abs(centres - min(STRETCH[1], x_end))))
    if b <= a:
        return {"note": "the flume is too short for the stretch"}
    w = centres[1] - centres[0]
    stored = w * (energy[:, a + 1:b].sum(axis=1) + 0.5 * (energy[:, a] + energy[:, b]))
    net = flux[:, a] - flux[:, b]
    inflow = np.concatenate([[0.0], np.cumsum(0.5 * (net[1:] + net[:-1]) * np.diff(t))])
    until = reflection_free_end(float(centres[b]), summary)
    at = [k for k, tk in enumerate(t) if abs(tk / T - round(tk / T)) < 1e-6 and tk <= until]
    return {"x": [float(centres[a]), float(centres[b])], "t": [float(t[k]) for k in at],
            "gained": [float(stored[k] - stored[0]) for k in at],
            "net_inflow": [float(inflow[k]) for k in at], "valid_until": float(until)}


def _linear_energy_heights(edges, T, d, points_per_bin: int = 16) -> list:
    """Each bin's energy height by linear wavemaker theory, the propagating wave and the
    paddle's evanescent modes (waves.theory.piston_energy_heights), the energy averaged over
    the bin at points_per_bin midpoints: what a lossless flume holds for the target stroke."""
    edges = np.asarray(edges, float)
    frac = (np.arange(points_per_bin) + 0.5) / points_per_bin
    x = edges[:-1, None] + frac * np.diff(edges)[:, None]
    H_E = piston_energy_heights(T, d, x.ravel())[0].reshape(x.shape)
    return np.sqrt((H_E ** 2).mean(axis=1)).tolist()


def _store(run_dir: Path, block: dict) -> dict:
    RunDir(run_dir).update_summary(wave_energy=block)
    return block


def _decay_per_m(centres, periods, name: str = "H_E", x_from: float = 1.0) -> float | None:
    """-d ln H / dx, least squares through the heights ``name`` (energy or flux) of every
    period's developed, unreflected bins from x_from on (1 m: past the paddle's evanescent
    zone, as the gauges')."""
    pts = [(x, v) for p in periods for x, v in zip(centres, p[name]) if v and x >= x_from]
    if len({x for x, _ in pts}) < 2:
        return None
    return decay_per_metre(*zip(*pts))
