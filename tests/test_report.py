"""The HTML run report (taichi_sph.report) on synthetic run directories."""

import html
import re
from html.parser import HTMLParser

import pytest

from taichi_sph.rundir import RunDir
from taichi_sph.viz.html_report import software_versions, write_report

PNG = b"\x89PNG\r\n\x1a\n"  # the files are only linked, never read

DESCRIPTION = 'Case 2 <script>alert("x")</script> & "plunging"'


def make_run(path, *, wave=True, analysis=False, images=(), status="completed"):
    rd = RunDir(path)
    rd.create()
    rd.write_case({"case": {"name": "paper_case2", "description": DESCRIPTION,
                            "t_end": 12.0}, "output": {"fps": 10}})
    summary = {
        "case": "paper_case2", "description": DESCRIPTION, "dx": 0.01, "h": 0.013,
        "rho0": 1000.0, "c0": 14.0, "g": 9.81, "n_fluid": 23456, "n_boundary": 1789,
        "steps": 98765, "t": 12.0, "t_end": 12.0, "wall_seconds": 3723.5,
        "particle_steps_per_second": 6.22e5, "mass_error": 0.0, "volume_error": -0.00321,
        "fluid_particles_lost": 3, "status": status,
        "domain": {"x_min": -0.1, "x_max": 8.0, "y_min": 0.0, "y_max": 0.8},
        "still_water_level": 0.4, "beach": {"toe": 3.0, "slope": 0.2},
        "walls": [], "gauges": [{"name": "g1", "x": 1.0}, {"name": "g2", "x": 2.0}],
        "snapshots": [{"index": 0, "t": 0.0, "file": "snapshots/00000.npz"},
                      {"index": 1, "t": 0.1, "file": "snapshots/00001.npz"}],
    }
    if status == "unstable":
        summary["message"] = "density out of range <rho> at t = 3.2 s"
    if wave:
        summary["wave"] = {"H": 0.1, "T": 0.8, "d": 0.4, "k": 6.789, "L": 0.9255,
                           "stroke": 0.0731}
    if analysis:
        # the layout of taichi_sph.stokes_check: per gauge name, plus "profile"
        summary["stokes"] = {
            "g1": {"x": 1.0, "t_window": [4.0, 9.6], "n_waves": 7, "H_measured": 0.0912,
                   "H_theory": 0.1, "ratio": 0.912, "a1": 0.045, "phase_lag_rad": 0.0421,
                   "T_measured": 0.8001},
            "g2": {"x": 2.0, "t_window": [5.0, 9.8], "n_waves": 6, "H_measured": 0.0945,
                   "H_theory": 0.1, "ratio": 0.945, "a1": 0.047, "phase_lag_rad": 0.0213,
                   "T_measured": 0.7998},
            "g3": {"x": 7.5, "note": "window too short"},
            "profile": {"t": 9.6, "file": "snapshots/00096.npz", "x_window": [1.0, 3.0],
                        "rms_error": 0.0123, "H_ratio": 0.93}}
        summary["breaker"] = {
            "smith_kraus": {"x_b": 4.567, "H_b": 0.1234, "h_b": 0.1122, "gamma_b": 1.0998,
                            "omega_b": 1.234, "type_offshore": "plunging",
                            "type_breaking": "plunging"},
            "max_height": {"x_b": 4.4, "H_b": 0.12, "h_b": 0.13, "gamma_b": 0.923,
                           "omega_b": 1.2, "type_offshore": "plunging",
                           "type_breaking": "spilling"},
            "xi0": 0.632}
    rd.write_summary(summary)
    for name in images:
        p = path / name
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_bytes(PNG)
    return rd


class _Collect(HTMLParser):
    def __init__(self):
        super().__init__()
        self.srcs, self.tags = [], []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        if tag == "img":
            self.srcs.append(dict(attrs)["src"])


def parse(text):
    p = _Collect()
    p.feed(text)
    return p


def test_minimal_report_has_the_numbers(tmp_path):
    make_run(tmp_path, wave=False)
    path = write_report(tmp_path)
    assert path == tmp_path / "report.html"
    text = path.read_text(encoding="utf-8")
    assert text.startswith("<!DOCTYPE html>")
    for needle in ("paper_case2", "23456", "1789", "98765", "completed", "3723.5",
                   "6.22e+05", "-0.00321", "0.013", "14"):
        assert needle in text, needle
    assert ">3<" in text  # particles lost
    assert "<h2>Wave</h2>" not in text and "Stokes" not in text and "Breaking" not in text
    assert "<img" not in text
    assert ".gif" not in text


def test_description_and_case_toml_are_escaped(tmp_path):
    make_run(tmp_path)
    text = write_report(tmp_path).read_text(encoding="utf-8")
    assert "<script>" not in text
    assert html.escape(DESCRIPTION) in text
    assert "script" not in parse(text).tags
    pre = re.search(r"<pre>(.*?)</pre>", text, re.S).group(1)
    assert "[case]" in pre and "&lt;script&gt;" in pre


def test_unstable_message_is_shown(tmp_path):
    make_run(tmp_path, status="unstable")
    text = write_report(tmp_path).read_text(encoding="utf-8")
    assert "unstable" in text and "density out of range &lt;rho&gt; at t = 3.2 s" in text


def test_wave_and_analysis_tables(tmp_path):
    make_run(tmp_path, analysis=True)
    text = write_report(tmp_path).read_text(encoding="utf-8")
    for needle in ("0.0731", "6.789", "0.9255",                      # wave
                   "H_measured", "H_theory", "0.912", "0.0421", "g2",  # stokes
                   "window too short", "rms_error", "0.0123",
                   "smith_kraus", "max_height", "gamma_b", "omega_b", "4.567", "1.0998",
                   "plunging", "spilling", "0.632"):                  # breaker
        assert needle in text, needle
    header = re.search(r"<tr><th>name</th>(.*?)</tr>", text).group(1)
    assert header.index("H_measured") < header.index("H_theory") < header.index("ratio") \
        < header.index("phase_lag_rad")
    assert "<td>profile</td>" not in text and "<caption>profile</caption>" in text
    assert "<td>g3</td>" in text


def test_images_by_relative_path(tmp_path):
    images = ("stokes.png", "profiles.png", "vectors.png", "breaker_b.png", "breaker_a.png",
              "animation.gif", "frames/00000.png", "frames/00001.png")
    make_run(tmp_path, images=images)
    srcs = parse(write_report(tmp_path).read_text(encoding="utf-8")).srcs
    assert srcs == ["stokes.png", "profiles.png", "vectors.png", "breaker_a.png",
                    "breaker_b.png", "animation.gif", "frames/00001.png"]
    for src in srcs:
        assert (tmp_path / src).is_file()  # relative to the run directory


@pytest.mark.parametrize("with_gif", [True, False])
def test_gif_only_when_present(tmp_path, with_gif):
    make_run(tmp_path, images=("profiles.png",) + (("animation.gif",) if with_gif else ()))
    text = write_report(tmp_path).read_text(encoding="utf-8")
    assert ("animation.gif" in text) == with_gif
    assert "profiles.png" in text


def test_versions_without_importing_taichi(tmp_path):
    import sys

    make_run(tmp_path)
    had_taichi = "taichi" in sys.modules
    text = write_report(tmp_path).read_text(encoding="utf-8")
    versions = software_versions()
    assert set(versions) >= {"python", "taichi_sph", "taichi", "numpy", "matplotlib"}
    for name in ("python", "taichi_sph", "taichi", "numpy", "matplotlib"):
        assert f"<th>{name}</th><td>{html.escape(versions[name])}</td>" in text
    assert ("taichi" in sys.modules) == had_taichi


def test_records_as_a_list(tmp_path):
    from taichi_sph.rundir import load_summary

    make_run(tmp_path)
    summary = load_summary(tmp_path)
    summary["breaker"] = [{"definition": "first_overturning", "x_b": 4.25, "H_b": 0.111,
                           "types": {"offshore": "plunging", "breaking": "plunging"}}]
    RunDir(tmp_path).write_summary(summary)
    text = write_report(tmp_path).read_text(encoding="utf-8")
    assert "<th>definition</th><th>x_b</th><th>H_b</th>" in text
    assert "types.offshore" in text and "first_overturning" in text and "4.25" in text
