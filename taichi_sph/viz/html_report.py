"""A self-contained HTML report of a run directory: ``<run_dir>/report.html``.

One page a user can share: the case (name, description, the resolved ``case.toml``), the key
numbers of ``summary.json`` (see ``docs/run_directory.md``), the wave parameters, the
``stokes``, ``breaker``, ``wave_statistics`` and ``reflection`` analysis tables when the
summary has them, the figures found in the run directory and the software versions. Reads
only the run directory, so it can be rerun on any run; uses only the standard library (no
taichi import: versions come from ``importlib.metadata``).

Images are referenced by paths relative to the run directory (nothing is embedded), so the
page keeps working when the whole directory is copied or zipped, and stays small.

Public API
----------
``write_report(run_dir) -> Path``
    Write ``<run_dir>/report.html`` (atomically) and return its path.
``html_page(run_dir) -> str``
    The page as a string.
``software_versions() -> dict``
    ``{"python": ..., "taichi_sph": ..., "taichi": ..., "numpy": ..., "matplotlib": ...,
    "meshio": ..., "imageio": ...}``; "not installed" for a missing package.

Figures shown, in this order, when present: ``stokes.png``, ``energy.png``, ``reflection.png``,
``profiles.png``, ``vectors.png``, ``breaker*.png``, ``animation.gif``, the last
``frames/NNNNN.png``, then any other ``*.png``/``*.gif``/``*.jpg``/``*.svg`` at the top of the
run directory.

``wave_statistics`` (:mod:`taichi_sph.analysis.wave_statistics`) is a table with one row per
gauge, ``reflection`` (:mod:`taichi_sph.analysis.reflection`) a table of its key numbers, one
row per harmonic, and its warnings, note or error.

``stokes`` and ``breaker`` are shown whatever their exact layout: a list of records (one per
gauge or per breaking definition) becomes one table; a dict of records becomes one table
with the keys as a first column (``stokes`` as written by :mod:`taichi_sph.analysis.stokes`:
one row per gauge, its ``profile`` entry a table of its own); other entries become a
key/value table. The columns come in the order ``name, x, H_measured, H_theory, ratio,
phase_lag(_rad), ...`` and ``definition, x_b, H_b, h_b, gamma_b, omega_b, ...`` (the types
and any further keys after those).
"""

from __future__ import annotations

import html
import importlib.metadata as metadata
import json
import math
import platform
import urllib.parse
from datetime import datetime, timezone
from pathlib import Path

from ..rundir import RunDir, atomic_write, load_summary

REPORT_NAME = "report.html"

__all__ = ["write_report", "html_page", "software_versions"]

PACKAGES = ("taichi_sph", "taichi", "numpy", "matplotlib", "meshio", "imageio")

STOKES_COLUMNS = ("name", "gauge", "x", "H_measured", "H_theory", "ratio", "phase_lag",
                  "phase_lag_rad", "phase_lag_s", "phase_lag_deg", "phase2_lag_rad",
                  "T_measured", "n_waves", "t_window")
BREAKER_COLUMNS = ("definition", "name", "x_b", "t_b", "H_b", "h_b", "gamma_b", "omega_b",
                   "xi0", "xi_b", "type", "type_offshore", "type_breaking")
WAVE_STATISTICS_COLUMNS = ("name", "x", "n_waves", "H_mean", "H_max", "T_mean", "mean_level",
                           "crest_mean", "trough_mean", "dry_fraction", "window", "note")
HARMONIC_COLUMNS = ("n", "a_I", "a_R", "Kr", "a_se", "phase_I", "phase_R", "L", "k",
                    "max_abs_sin", "condition", "misfit", "note")
REFLECTION_ROWS = (("gauges", "gauges", ""), ("x", "gauge positions x", "m"),
                   ("method", "method", ""), ("H_incident", "incident height H_I", "m"),
                   ("H_reflected", "reflected height H_R", "m"),
                   ("Kr", "reflection coefficient Kr = H_R / H_I", ""),
                   ("Kr_battjes", "Battjes (1974) Kr = min(1, 0.1 xi0^2)", ""),
                   ("xi0", "surf similarity xi0", ""), ("window", "window", "s"),
                   ("n_periods", "whole periods", ""), ("window_rule", "window rule", ""),
                   ("t_reflected", "reflected waves developed at all gauges from", "s"))
#: entries of a section dict shown as a table of their own, not as a row of the main table
APART = {"stokes": ("profile",), "breaker": ()}

FIGURES = (("stokes.png", "Generated waves at the gauges against 2nd-order Stokes theory"),
           ("energy.png", "The waves' energy along the flume, and the paddle's work"),
           ("reflection.png", "Incident and reflected waves separated at the reflection "
            "gauges"),
           ("runup.png", "Run-up: the shoreline's height above still water"),
           ("surf_strip.png", "The breaker's moments: steep face, overturn, touchdown, "
            "splash-up, second jet (as found)"),
           ("profiles.png", "Free-surface profiles"),
           ("vectors.png", "Velocity vectors"))

CSS = """
body{font-family:system-ui,-apple-system,"Segoe UI",Roboto,sans-serif;max-width:70em;
margin:2em auto;padding:0 1em;color:#222;line-height:1.4}
h1{margin-bottom:.2em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.6em}
table{border-collapse:collapse;margin:.6em 0}
th,td{border:1px solid #ccc;padding:.25em .6em;text-align:left;vertical-align:top}
th{background:#f3f3f3}td.num{text-align:right;font-variant-numeric:tabular-nums}
pre{background:#f7f7f7;border:1px solid #ddd;padding:.8em;overflow:auto;font-size:.9em}
figure{margin:1em 0}figure img{max-width:100%;border:1px solid #ddd}
figcaption{color:#555;font-size:.9em}
.status{display:inline-block;padding:.1em .6em;border-radius:.3em;color:#fff;
background:#777}
.status-completed{background:#2a7a2a}.status-unstable{background:#b22}
.status-interrupted{background:#c80}
.muted{color:#666}.wide{overflow-x:auto}caption{text-align:left;font-weight:600}
"""


def software_versions() -> dict:
    """Versions of Python and the packages, read with importlib.metadata (nothing imported)."""
    versions = {"python": platform.python_version()}
    for name in PACKAGES:
        try:
            versions[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


# ----------------------------------------------------------------------------- formatting

def _e(value) -> str:
    return html.escape(str(value), quote=True)


def _fmt(value) -> str:
    """A value as (unescaped) text: numbers to 4-5 significant digits."""
    if value is None:
        return "–"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if not math.isfinite(value):
            return str(value)
        if value == 0.0:
            return "0"
        if 1e-3 <= abs(value) < 1e6:
            return f"{value:.5g}"
        return f"{value:.4e}"
    if isinstance(value, str):
        return value
    if isinstance(value, (list, tuple)) and all(
            isinstance(v, (int, float, str)) or v is None for v in value) and len(value) <= 8:
        return "[" + ", ".join(_fmt(v) for v in value) + "]"
    text = json.dumps(value, separators=(", ", ": "), default=str)
    return text if len(text) <= 200 else text[:197] + "..."


def _cell(value) -> str:
    cls = ' class="num"' if isinstance(value, (int, float)) and not isinstance(value, bool) \
        else ""
    return f"<td{cls}>{_e(_fmt(value))}</td>"


def _kv_table(rows, caption="") -> str:
    """rows: (label, value[, unit]) -> a two-column table."""
    out = ["<table>"] + ([f"<caption>{_e(caption)}</caption>"] if caption else [])
    for row in rows:
        label, value = row[0], row[1]
        unit = row[2] if len(row) > 2 else ""
        text = _e(_fmt(value)) + (f" {_e(unit)}" if unit else "")
        cls = ' class="num"' if isinstance(value, (int, float)) and not isinstance(value, bool) \
            else ""
        out.append(f"<tr><th>{_e(label)}</th><td{cls}>{text}</td></tr>")
    out.append("</table>")
    return "\n".join(out)


def _is_records(value) -> bool:
    return isinstance(value, list) and bool(value) and all(isinstance(v, dict) for v in value)


def _flatten(record: dict) -> dict:
    """One level of nested dicts as "outer.inner" keys (e.g. types.offshore)."""
    flat = {}
    for key, value in record.items():
        if isinstance(value, dict) and value and not any(isinstance(v, (dict, list))
                                                         for v in value.values()):
            for inner, v in value.items():
                flat[f"{key}.{inner}"] = v
        else:
            flat[str(key)] = value
    return flat


def _records_table(records, preferred, caption="") -> str:
    records = [_flatten(r) for r in records]
    keys = []
    for r in records:
        keys.extend(k for k in r if k not in keys)
    order = [k for k in preferred if k in keys]
    order += [k for k in keys if k not in order]
    out = ['<div class="wide"><table>']
    if caption:
        out.append(f"<caption>{_e(caption)}</caption>")
    out.append("<tr>" + "".join(f"<th>{_e(k)}</th>" for k in order) + "</tr>")
    for r in records:
        out.append("<tr>" + "".join(_cell(r.get(k)) for k in order) + "</tr>")
    out.append("</table></div>")
    return "\n".join(out)


def _section_tables(value, preferred, apart=()) -> str:
    """Tables for a ``stokes``/``breaker`` entry of any reasonable layout: records (a list
    of dicts, or dicts keyed by name) as tables, the keys in ``apart`` and scalars as
    key/value tables."""
    if _is_records(value):
        return _records_table(value, preferred)
    if not isinstance(value, dict):
        return f"<pre>{_e(json.dumps(value, indent=1, default=str))}</pre>"
    parts, scalars, named = [], [], []
    for key, item in value.items():
        if _is_records(item):
            parts.append(_records_table(item, preferred, caption=str(key)))
        elif isinstance(item, dict) and key in apart:
            parts.append(_kv_table([(k, v) for k, v in _flatten(item).items()],
                                   caption=str(key)))
        elif isinstance(item, dict) and item:
            named.append({preferred[0]: key} | item
                         if preferred[0] not in item else dict(item))
        else:
            scalars.append((str(key), item))
    if named:
        parts.insert(0, _records_table(named, preferred))
    if scalars:
        parts.append(_kv_table(scalars))
    return "\n".join(parts)


def _href(rel: str) -> str:
    return _e(urllib.parse.quote(rel))


# ----------------------------------------------------------------------------- sections

def _description(run_dir: Path, summary: dict) -> str:
    if summary.get("description"):
        return str(summary["description"])
    try:
        return str(RunDir(run_dir).read_case().get("case", {}).get("description", ""))
    except (OSError, ValueError):
        return ""


def _duration(seconds) -> str:
    if not isinstance(seconds, (int, float)) or not math.isfinite(seconds):
        return _fmt(seconds)
    s = int(round(seconds))
    return f"{_fmt(float(seconds))} s ({s // 3600}:{s // 60 % 60:02d}:{s % 60:02d})"


def _key_numbers(summary: dict) -> str:
    s = summary
    rows = []

    def add(label, key, unit=""):
        if key in s:
            rows.append((label, s[key], unit))

    add("fluid particles", "n_fluid")
    add("boundary particles", "n_boundary")
    add("particle spacing dx", "dx", "m")
    add("smoothing length h", "h", "m")
    if isinstance(s.get("h"), (int, float)) and isinstance(s.get("dx"), (int, float)) \
            and s["dx"]:
        rows.append(("h / dx", s["h"] / s["dx"]))
    add("reference density rho0", "rho0", "kg/m^3")
    add("sound speed c0", "c0", "m/s")
    add("gravity g", "g", "m/s^2")
    add("steps", "steps")
    add("time reached t", "t", "s")
    add("time asked for t_end", "t_end", "s")
    if "wall_seconds" in s:
        rows.append(("wall time", _duration(s["wall_seconds"])))
    add("particle-steps per second", "particle_steps_per_second")
    add("status", "status")
    add("message", "message")
    add("mass error", "mass_error")
    add("volume error", "volume_error")
    add("fluid particles lost", "fluid_particles_lost")
    if isinstance(s.get("snapshots"), list):
        rows.append(("snapshots", len(s["snapshots"])))
    if isinstance(s.get("domain"), dict):
        d = s["domain"]
        rows.append(("domain", "x {} .. {} m, y {} .. {} m".format(
            *(_fmt(d.get(k)) for k in ("x_min", "x_max", "y_min", "y_max")))))
    add("still-water level", "still_water_level", "m")
    if isinstance(s.get("beach"), dict):
        b = s["beach"]
        slope = b.get("slope")
        text = f"toe at x = {_fmt(b.get('toe'))} m, slope m = {_fmt(slope)}"
        if isinstance(slope, (int, float)) and slope > 0:
            text += f" (1/{_fmt(1.0 / slope)})"
        rows.append(("beach", text))
    if isinstance(s.get("gauges"), list) and s["gauges"]:
        rows.append(("gauges", ", ".join(
            f"{g.get('name')} (x = {_fmt(g.get('x'))} m)" for g in s["gauges"]
            if isinstance(g, dict))))
    return _kv_table(rows)


def _wave(wave: dict) -> str:
    units = {"H": "m", "T": "s", "d": "m", "k": "1/m", "L": "m", "stroke": "m"}
    labels = {"H": "wave height H", "T": "period T", "d": "depth at the paddle d",
              "k": "wave number k", "L": "wavelength L", "stroke": "paddle stroke"}
    rows = [(labels[k], wave[k], units[k]) for k in units if k in wave]
    rows += [(str(k), v) for k, v in wave.items() if k not in units]
    return _kv_table(rows)


def _reflection(block) -> str:
    """The ``reflection`` block: its key numbers, then one row per harmonic, then the
    warnings, note or error."""
    if not isinstance(block, dict):
        return _section_tables(block, HARMONIC_COLUMNS)
    value = {"gauges": ", ".join(map(str, block["gauges"]))} \
        if isinstance(block.get("gauges"), list) else {}
    rows = [(label, value.get(key, block[key]), unit) for key, label, unit in REFLECTION_ROWS
            if key in block]
    known = {key for key, _, _ in REFLECTION_ROWS} | {"harmonics", "warnings", "note", "error"}
    rows += [(key, item) for key, item in block.items() if key not in known]
    parts = [_kv_table(rows)]
    if _is_records(block.get("harmonics")):
        parts.append(_records_table(block["harmonics"], HARMONIC_COLUMNS, caption="harmonics"))
    for key in ("error", "note"):
        if block.get(key):
            parts.append(f"<p><strong>{key}:</strong> {_e(block[key])}</p>")
    for text in block.get("warnings") or []:
        parts.append(f'<p class="muted">warning: {_e(text)}</p>')
    return "\n".join(parts)


def _figures(run_dir: Path, summary: dict) -> list[tuple[str, str]]:
    """(relative path, caption) of the images present, in report order."""
    found = [(name, caption) for name, caption in FIGURES if (run_dir / name).is_file()]
    found += [(p.name, "Breaking: " + p.stem) for p in sorted(run_dir.glob("breaker*.png"))]
    if (run_dir / "animation.gif").is_file():
        found.append(("animation.gif", "Animation (particles coloured by speed)"))
    frames = sorted((run_dir / "frames").glob("[0-9]*.png"))
    if frames:
        last = frames[-1]
        caption = "Last frame"
        for entry in summary.get("snapshots") or []:
            if isinstance(entry, dict) and str(entry.get("index")).zfill(5) == last.stem:
                caption += f", t = {_fmt(entry.get('t'))} s"
                break
        found.append((f"frames/{last.name}", caption))
    seen = {rel for rel, _ in found}
    others = sorted(p for ext in ("png", "gif", "jpg", "jpeg", "svg")
                    for p in run_dir.glob(f"*.{ext}") if p.name not in seen)
    found += [(p.name, p.stem) for p in others]
    return found


def _figure_html(rel: str, caption: str) -> str:
    return (f'<figure><a href="{_href(rel)}"><img src="{_href(rel)}" alt="{_e(caption)}" '
            f'loading="lazy"></a><figcaption>{_e(caption)} '
            f'(<code>{_e(rel)}</code>)</figcaption></figure>')


def _files(run_dir: Path) -> str:
    names = ("summary.json", "case.toml", "gauges.csv", "vtk/particles.pvd")
    items = [f'<li><a href="{_href(n)}"><code>{_e(n)}</code></a></li>'
             for n in names if (run_dir / n).is_file()]
    n_snap = len(list((run_dir / "snapshots").glob("*.npz")))
    if n_snap:
        items.append(f"<li><code>snapshots/</code>: {n_snap} particle snapshots (.npz)</li>")
    return "<ul>\n" + "\n".join(items) + "\n</ul>" if items else ""


def html_page(run_dir) -> str:
    """The report page of a run directory, as a string."""
    run_dir = Path(run_dir)
    summary = load_summary(run_dir)
    name = str(summary.get("case") or run_dir.name)
    status = str(summary.get("status", "unknown"))
    description = _description(run_dir, summary)
    now = datetime.now(timezone.utc).isoformat(timespec="seconds")

    body = [f"<h1>Run report: {_e(name)}</h1>",
            f'<p><span class="status status-{_e(status)}">{_e(status)}</span>'
            + (f" {_e(summary['message'])}" if summary.get("message") else "") + "</p>"]
    if description:
        body.append(f'<p class="description">{_e(description)}</p>')
    body.append(f'<p class="muted">taichi_sph 2D WCSPH wave flume; report written {_e(now)}'
                "</p>")

    body += ["<h2>Key numbers</h2>", _key_numbers(summary)]
    if isinstance(summary.get("wave"), dict):
        body += ["<h2>Wave</h2>", _wave(summary["wave"])]
    if "stokes" in summary:
        body += ["<h2>Generated waves against Stokes theory</h2>",
                 _section_tables(summary["stokes"], STOKES_COLUMNS, APART["stokes"])]
    if "breaker" in summary:
        body += ["<h2>Breaking</h2>", _section_tables(summary["breaker"], BREAKER_COLUMNS,
                                                          APART["breaker"])]
    if "wave_statistics" in summary:
        body += ["<h2>Wave statistics at the gauges</h2>",
                 _section_tables(summary["wave_statistics"], WAVE_STATISTICS_COLUMNS)]
    if "reflection" in summary:
        body += ["<h2>Incident and reflected waves</h2>", _reflection(summary["reflection"])]
    if "velocity_field" in summary:
        body += ["<h2>Velocity field under the waves</h2>",
                 _section_tables(summary["velocity_field"], ("x", "amplitude_ratio", "noise"))]
    if "runup" in summary:
        runup = {k: v for k, v in summary["runup"].items()
                 if k not in ("t", "x_shoreline", "R_series")}
        body += ["<h2>Run-up</h2>", _section_tables(runup, ("t", "R", "x", "developed"),
                                                     ("per_wave",))]

    figures = _figures(run_dir, summary)
    if figures:
        body.append("<h2>Figures</h2>")
        body += [_figure_html(rel, caption) for rel, caption in figures]

    case_toml = run_dir / "case.toml"
    if case_toml.is_file():
        body += ["<h2>Case file (<code>case.toml</code>)</h2>",
                 f"<pre>{_e(case_toml.read_text(errors='replace'))}</pre>"]

    files = _files(run_dir)
    if files:
        body += ["<h2>Files</h2>", files]

    versions = software_versions()
    body += ["<h2>Software</h2>",
             '<p class="muted">Versions installed where this report was written.</p>',
             _kv_table(list(versions.items()) + [("platform", platform.platform())])]
    if isinstance(summary.get("versions"), dict):
        body += ['<p class="muted">Versions recorded by the run.</p>',
                 _kv_table(list(summary["versions"].items()))]

    return ("<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
            "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n"
            f"<title>{_e(name)}: taichi_sph run report</title>\n<style>{CSS}</style>\n"
            "</head>\n<body>\n" + "\n".join(body) + "\n</body>\n</html>\n")


def write_report(run_dir) -> Path:
    """Write ``<run_dir>/report.html`` and return its path."""
    run_dir = Path(run_dir)
    text = html_page(run_dir)
    path = run_dir / REPORT_NAME
    atomic_write(path, lambda f: f.write(text.encode("utf-8")))
    return path
