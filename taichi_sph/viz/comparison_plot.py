"""comparison.png of ``taichi-sph compare``: per run, H/H_theory along the flume and the
velocity field's amplitude and noise per window; and convergence.png, the same numbers against
dx where the runs differ in it: the height per gauge, its decay per metre beside the viscous
share, the phase lead per metre beside Stokes' third order. From the rows of
compare.comparison_rows."""

from __future__ import annotations

from matplotlib.figure import Figure

from .style import save_figure

PANELS = (("H/H_theory", "H / H_theory"), ("velocity amplitude_ratio", "U / U_theory"),
          ("velocity noise", "velocity noise / U"))


def _metres(where: str) -> float:
    """x of a gauge ("2 m") or the middle of a window ("1-2 m")."""
    a, _, b = where.removesuffix(" m").partition("-")
    return (float(a) + float(b or a)) / 2


def plot_comparison(rows: list[dict], path) -> None:
    fig = Figure(figsize=(12, 3.8))
    axes = fig.subplots(1, len(PANELS))
    runs = list(dict.fromkeys(r["run"] for r in rows))
    for ax, (quantity, label) in zip(axes, PANELS):
        for run in runs:
            pts = sorted((_metres(r["where"]), r["value"]) for r in rows
                         if r["run"] == run and r["quantity"] == quantity)
            if pts:
                ax.plot(*zip(*pts), marker="o", ms=4, label=run)
        ax.set_xlabel("x [m]: gauge, or middle of the window")
        ax.set_ylabel(label)
        ax.grid(alpha=0.3)
    for ax, ref in zip(axes, (1.0, 1.0, None)):
        if ref is not None:
            ax.axhline(ref, color="k", lw=0.8, ls="--")
    axes[0].legend(fontsize=7)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)


def _against_dx(rows: list[dict], quantity: str) -> dict[str, list[tuple[float, float]]]:
    """{where: [(dx [mm], value), ...] in order of dx} for one quantity."""
    out: dict[str, list[tuple[float, float]]] = {}
    for r in rows:
        if r["quantity"] == quantity:
            out.setdefault(r["where"], []).append((1000 * float(r["dx"]), float(r["value"])))
    return {w: sorted(p) for w, p in out.items()}


def _lines(ax, rows, measured, reference, scale):
    """Each measured quantity against dx (markers), its theory value (dashed), times scale."""
    for quantity, style in ([(q, dict(marker="o", ms=4)) for q in measured]
                            + [(reference, dict(ls="--", color="k", lw=0.8))]):
        for where, pts in _against_dx(rows, quantity).items():
            dx, v = zip(*pts)
            ax.plot(dx, [scale * y for y in v], label=f"{quantity}, {where}", **style)
    ax.legend(fontsize=7)


def plot_convergence(rows: list[dict], path) -> None:
    fig = Figure(figsize=(12, 3.8))
    ax_h, ax_decay, ax_lead = fig.subplots(1, 3)
    gauges = _against_dx(rows, "H/H_theory")
    for where in sorted(gauges, key=_metres):
        if _metres(where) >= 1.0:
            ax_h.plot(*zip(*gauges[where]), marker="o", ms=4, label=where)
    ax_h.axhline(1.0, color="k", lw=0.8, ls="--")
    ax_h.axhspan(0.95, 1.05, color="0.9", zorder=0)
    ax_h.set_ylabel("H / H_theory")
    ax_h.legend(fontsize=7)
    _lines(ax_decay, rows, ("height decay per m", "energy decay per m"),
           "viscous decay per m", 100)
    ax_decay.set_ylabel("height lost [%/m]")
    _lines(ax_lead, rows, ("phase lead per m",), "third-order lead per m", 1)
    ax_lead.set_ylabel("phase lead [rad/m]")
    for ax in (ax_h, ax_decay, ax_lead):
        ax.set_xlabel("dx [mm]")
        ax.set_xlim(left=0.0)
        ax.grid(alpha=0.3)
    fig.tight_layout()
    save_figure(fig, path, dpi=110)
