"""Figures and the table of the breaker analysis (the paper's Figs. 3, 9 and 10).

Plain numpy + matplotlib (``Figure`` + ``FigureCanvasAgg``, no pyplot state), no Taichi.
Input: rows from :func:`cases_from_runs` (one per run directory, from ``summary["breaker"]``
written by :func:`taichi_sph.breaker.analyze_breaking`) or hand-made dicts with the same keys.

* :func:`classification_chart`: Fig. 3, the surf-similarity classification (Battjes 1974,
  docs/references.md 3): beach slope m = tan(beta) against H0/L0, with the lines xi0 = 0.5 and 3.3
  between spilling, plunging and surging/collapsing, and each case at its (H0/L0, m),
  marked by its observed type.
* :func:`indices_plot`: Figs. 9-10, gamma_b = Hb/hb against Hb/(g T^2) with Weggel's (1972)
  curves (docs/references.md 2.1), and Omega_b = Hb/H0 against H0/L0 with Munk's (1949) and Komar &
  Gaughan's (1972) curves (docs/references.md 2.2-2.3); every case for its three break-point
  definitions (filled circle: incipient, the one ``figures_use`` names; half-filled diamond:
  the front face vertical; open square: max height), each tied by a thin line to a small
  marker at its gauge reading (H_b as a gauge at x_b records it, analysis/breaking.py).
"""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from ..rundir import load_summary
from ..waves.breaker_formulas import (
    BATTJES_THRESHOLDS,
    komar_gaughan_omega_b,
    munk_omega_b,
    weggel_gamma_b,
)
from ..waves.theory import G
from .style import save_figure

DEFINITIONS = ("incipient", "vertical_face", "max_height")
DEF_STYLE = {"incipient": dict(marker="o", fillstyle="full", label="incipient (overturn)"),
             "vertical_face": dict(marker="D", fillstyle="left", label="front face vertical"),
             "max_height": dict(marker="s", fillstyle="none", label="max. wave height")}
TYPE_MARKER = {"spilling": "o", "plunging": "v", "surging/collapsing": "^", "none": "x"}
PER_DEF = ("x_b", "t_b", "H_b", "h_b", "gamma_b", "omega_b", "gamma_b_weggel", "H_b_gauge",
           "gamma_b_gauge", "omega_b_gauge", "gamma_b_weggel_gauge")
COLUMNS = (["name", "dx", "slope", "H0", "T", "L0", "H0_over_L0", "xi0", "type_predicted",
            "type_observed", "figures_use", "omega_b_munk", "omega_b_komar_gaughan"]
           + [f"{d}_{k}" for d in DEFINITIONS for k in PER_DEF])
H0L0_LIMIT = 0.142  # deep-water steepness limit (Miche), docs/references.md 2.8


# ------------------------------------------------------------------------ table
def cases_from_runs(run_dirs) -> list[dict]:
    """One row per run directory from its ``summary["breaker"]`` (analysed if missing).

    Keys: ``COLUMNS`` (name = the run directory's name, which tells the conditions of a
    sweep apart, where the case name is the same for all; per definition
    ``<definition>_<key>`` for each key of ``PER_DEF``); None where unknown.
    """
    rows = []
    for rd in run_dirs:
        rd = Path(rd)
        summary = load_summary(rd)
        br = summary.get("breaker")
        if not br:
            from .breaker import analyze_breaking

            br = analyze_breaking(rd)
        row = {"name": rd.name, "dx": summary.get("dx")}
        for k in ("slope", "H0", "T", "L0", "H0_over_L0", "xi0", "type_predicted",
                  "type_observed", "figures_use", "omega_b_munk", "omega_b_komar_gaughan"):
            row[k] = br.get(k)
        for d in DEFINITIONS:
            entry = br.get(d) or {}
            for k in PER_DEF:
                row[f"{d}_{k}"] = entry.get(k)
        rows.append(row)
    return rows


def write_table(rows, csv_path):
    """rows as CSV with the ``COLUMNS`` header (extra keys appended); empty cell for None."""
    cols = list(COLUMNS) + sorted({k for r in rows for k in r} - set(COLUMNS))
    csv_path = Path(csv_path)
    with open(csv_path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(cols)
        for r in rows:
            w.writerow(["" if r.get(c) is None else
                        (f"{r[c]:.6g}" if isinstance(r[c], float) else r[c]) for c in cols])
    return csv_path


# ------------------------------------------------------------------------ helpers
def _num(v):
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) else None


def _slope_label(m):
    inv = 1.0 / m
    return f"1/{inv:.0f}" if abs(inv - round(inv)) < 1e-6 else f"{m:.3g}"


def _colours(n):
    from matplotlib import colormaps

    cmap = colormaps["tab10"]
    return [cmap(i % 10) for i in range(n)]


# ------------------------------------------------------------------------ Fig. 3
def classification_chart(cases, path):
    """Fig. 3: slope m against H0/L0 (log-log), Battjes' xi0 = 0.5 and 3.3 lines, the cases.

    cases: dicts with name, H0_over_L0, slope, type_observed (type_predicted optional).
    Writes a PNG to path and returns the path.
    """
    fig = Figure(figsize=(7.5, 5.6), dpi=120)
    ax = fig.add_subplot(1, 1, 1)
    s = np.logspace(-3, np.log10(0.2), 200)
    lo, hi = BATTJES_THRESHOLDS["offshore"]
    y0, y1 = 0.01, 1.5
    ax.fill_between(s, y0, np.clip(lo * np.sqrt(s), y0, y1), color="#dbe9f6", lw=0)
    ax.fill_between(s, np.clip(lo * np.sqrt(s), y0, y1), np.clip(hi * np.sqrt(s), y0, y1),
                    color="#fde3c8", lw=0)
    ax.fill_between(s, np.clip(hi * np.sqrt(s), y0, y1), y1, color="#dcefd9", lw=0)
    ax.plot(s, lo * np.sqrt(s), "k-", lw=1.2)
    ax.plot(s, hi * np.sqrt(s), "k--", lw=1.2)
    ax.text(0.0013, lo * np.sqrt(0.0013) * 1.25, r"$\xi_0 = 0.5$", fontsize=9)
    ax.text(0.0013, hi * np.sqrt(0.0013) * 1.25, r"$\xi_0 = 3.3$", fontsize=9)
    ax.text(0.05, 0.04, "spilling", fontsize=11, color="#1f4e79", ha="center")
    ax.text(0.004, 0.09, "plunging", fontsize=11, color="#9c4a00", ha="center")
    ax.text(0.0025, 0.6, "surging / collapsing", fontsize=11, color="#2e6b2a", ha="center")
    ax.axvline(H0L0_LIMIT, color="0.4", lw=0.8, ls=":")
    ax.text(H0L0_LIMIT * 0.95, 1.05, "deep-water\nlimit 0.142", fontsize=7, ha="right",
            va="top", color="0.3")
    colours = _colours(len(cases))
    placed = []
    for c, col in zip(cases, colours):
        x, m = _num(c.get("H0_over_L0")), _num(c.get("slope"))
        if x is None or m is None or x <= 0 or m <= 0:
            continue
        obs = c.get("type_observed") or "none"
        ax.plot([x], [m], TYPE_MARKER.get(obs, "D"), color=col, ms=9, mec="k", mew=0.8,
                ls="none")
        # stagger the labels of cases that sit on (nearly) the same point
        # (a label is about 0.4 decades of H0/L0 wide and 0.06 decades of m tall)
        n = sum(-0.1 < np.log10(x / px) < 0.45 and abs(np.log10(m / pm)) < 0.06
                for px, pm in placed)
        placed.append((x, m))
        ax.annotate(f"{c.get('name', '')}: {obs}", (x, m), xytext=(7, 3 - 11 * n),
                    textcoords="offset points", fontsize=7.5, color=col if n else "k")
    for obs, mk in TYPE_MARKER.items():
        ax.plot([], [], mk, color="0.6", mec="k", ls="none", label=f"observed: {obs}")
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xlim(s[0], s[-1])
    ax.set_ylim(y0, y1)
    ticks = [1 / 100, 1 / 50, 1 / 20, 1 / 10, 1 / 5, 1 / 2, 1.0]
    ax.set_yticks(ticks)
    ax.set_yticklabels([_slope_label(t) for t in ticks])
    ax.set_xlabel(r"deep-water wave steepness $H_0/L_0$")
    ax.set_ylabel(r"beach slope $m = \tan\beta$")
    ax.set_title(r"Breaker type by surf similarity $\xi_0 = m/\sqrt{H_0/L_0}$ (Battjes 1974)",
                 fontsize=11)
    ax.legend(loc="lower right", fontsize=8, framealpha=0.9)
    ax.grid(True, which="major", alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path, fig.dpi)


# ------------------------------------------------------------------------ Figs. 9-10
def indices_plot(cases, path, *, g=G):
    """Figs. 9-10: gamma_b vs Hb/(g T^2) with Weggel, Omega_b vs H0/L0 with Munk, K&G.

    cases: rows as from :func:`cases_from_runs` (slope, T, H0_over_L0 and per definition
    ``<def>_H_b``, ``<def>_gamma_b``, ``<def>_omega_b``). Writes a PNG, returns the path.
    """
    fig = Figure(figsize=(12.0, 5.6), dpi=120)
    ax1 = fig.add_subplot(1, 2, 1)
    ax2 = fig.add_subplot(1, 2, 2)
    colours = _colours(len(cases))

    # left: gamma_b against Hb / (g T^2), Weggel curves
    xmax = 0.03
    for c in cases:
        for d in DEFINITIONS:
            H, T = _num(c.get(f"{d}_H_b")), _num(c.get("T"))
            if H is not None and T:
                xmax = max(xmax, 1.15 * H / (g * T * T))
    xw = np.linspace(0.0, xmax, 100)
    slopes = [1 / 5, 1 / 10]
    for c in cases:
        m = _num(c.get("slope"))
        if m and all(abs(m - s) > 1e-9 for s in slopes):
            slopes.append(m)
    for m, ls in zip(slopes, ["-", "--", "-.", ":", (0, (5, 1)), (0, (3, 1, 1, 1))] * 3):
        gam = [weggel_gamma_b(x * g, 1.0, m, g=g) for x in xw]  # Hb/(gT^2) = x with T = 1
        ax1.plot(xw, gam, color="k", ls=ls, lw=1.1, label=f"Weggel (1972), m = {_slope_label(m)}")
    ax1.axhline(0.78, color="0.5", lw=0.8, ls=":", label="McCowan 0.78")

    # right: Omega_b against H0/L0, Munk and Komar & Gaughan
    s = np.logspace(np.log10(0.002), np.log10(0.15), 100)
    ax2.plot(s, [munk_omega_b(x, 1.0) for x in s], "k-", lw=1.1, label="Munk (1949)")
    ax2.plot(s, [komar_gaughan_omega_b(x, 1.0) for x in s], "k--", lw=1.1,
             label="Komar & Gaughan (1972)")

    for c, col in zip(cases, colours):
        T = _num(c.get("T"))
        for d in DEFINITIONS:
            st = DEF_STYLE[d]
            H, gam, om = (_num(c.get(f"{d}_H_b")), _num(c.get(f"{d}_gamma_b")),
                          _num(c.get(f"{d}_omega_b")))
            kw = dict(marker=st["marker"], fillstyle=st["fillstyle"], color=col, ms=8,
                      mew=1.5, ls="none")
            Hg, gam_g, om_g = (_num(c.get(f"{d}_H_b_gauge")), _num(c.get(f"{d}_gamma_b_gauge")),
                               _num(c.get(f"{d}_omega_b_gauge")))
            small = dict(kw, ms=4, mew=1.0)  # the gauge's reading, tied to the profile's
            if H is not None and gam is not None and T:
                ax1.plot([H / (g * T * T)], [gam], **kw)
                if Hg is not None and gam_g is not None:
                    ax1.plot([H / (g * T * T), Hg / (g * T * T)], [gam, gam_g], color=col,
                             lw=0.8, alpha=0.6)
                    ax1.plot([Hg / (g * T * T)], [gam_g], **small)
            s0 = _num(c.get("H0_over_L0"))
            if om is not None and s0 is not None:
                ax2.plot([s0], [om], **kw)
                if om_g is not None:
                    ax2.plot([s0, s0], [om, om_g], color=col, lw=0.8, alpha=0.6)
                    ax2.plot([s0], [om_g], **small)
    for ax in (ax1, ax2):  # legend: the cases by colour, the definitions by marker
        for c, col in zip(cases, colours):
            ax.plot([], [], marker="o", color=col, ls="none", ms=7, label=str(c.get("name", "")))
        for d in DEFINITIONS:
            st = DEF_STYLE[d]
            ax.plot([], [], marker=st["marker"], fillstyle=st["fillstyle"], color="0.3",
                    ls="none", ms=8, mew=1.5, label=st["label"])
        ax.plot([], [], marker="o", color="0.3", ls="-", lw=0.8, ms=4,
                label="small: H_b a gauge at x_b records")
    ax1.set_xlim(0.0, xmax)
    ax1.set_xlabel(r"$H_b/(gT^2)$")
    ax1.set_ylabel(r"breaker depth index $\gamma_b = H_b/h_b$")
    ax1.set_title("Breaker depth index (Fig. 9)", fontsize=11)
    ax1.legend(fontsize=7.5, loc="upper right", ncol=2)
    ax1.grid(True, alpha=0.3)
    ax2.set_xscale("log")
    ax2.set_xlim(s[0], s[-1])
    ax2.set_xlabel(r"$H_0/L_0$")
    ax2.set_ylabel(r"breaker height index $\Omega_b = H_b/H_0$")
    ax2.set_title("Breaker height index (Fig. 10)", fontsize=11)
    ax2.legend(fontsize=7.5, loc="upper right", ncol=2)
    ax2.grid(True, which="both", alpha=0.3)
    fig.tight_layout()
    return save_figure(fig, path, fig.dpi)
