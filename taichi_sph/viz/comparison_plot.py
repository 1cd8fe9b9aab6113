"""comparison.png of ``taichi-sph compare``: per run, H/H_theory along the flume and the
velocity field's amplitude and noise per window, from the rows of compare.comparison_rows."""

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
