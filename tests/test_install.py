"""The package as a user installs it: a wheel (not the source tree) carries every subpackage
and the built-in cases, and finds them from any directory."""

import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
CASES = sorted(p.name for p in (ROOT / "cases").glob("*.toml"))


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """The wheel built from this checkout, unpacked into a folder of its own."""
    tmp = tmp_path_factory.mktemp("wheel")
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation",
                    "--quiet", "-w", str(tmp / "dist"), str(ROOT)], check=True)
    wheel = next((tmp / "dist").glob("taichi_sph-*.whl"))
    subprocess.run([sys.executable, "-m", "pip", "install", "--no-deps", "--quiet",
                    "--target", str(tmp / "site"), str(wheel)], check=True)
    return wheel, tmp / "site"


def test_wheel_carries_the_cases(installed):
    """Every TOML file of cases/ is in the wheel as taichi_sph/cases/NAME.toml, and the
    schemes that cases extend (cases/schemes/) beside them."""
    wheel, _ = installed
    names = zipfile.ZipFile(wheel).namelist()
    assert CASES and all(f"taichi_sph/cases/{c}" in names for c in CASES)
    assert "taichi_sph/cases/schemes/wave.toml" in names
    assert "taichi_sph/sph/solver.py" in names and "taichi_sph/analysis/breaking.py" in names


def test_installed_package_finds_cases_from_anywhere(installed, tmp_path):
    """From another directory, the installed package (not this checkout) lists the built-in
    cases and gives the pre-flight report of case 2."""
    _, site = installed
    env = dict(os.environ, PYTHONPATH=str(site), TI_SKIP_VERSION_CHECK="ON")
    where = subprocess.run([sys.executable, "-c", "import taichi_sph; print(taichi_sph.__file__)"],
                           cwd=tmp_path, env=env, capture_output=True, text=True, check=True)
    assert where.stdout.strip().startswith(str(site))
    info = subprocess.run([sys.executable, "-m", "taichi_sph.cli", "info", "case2",
                           "--no-measure"], cwd=tmp_path, env=env, capture_output=True, text=True)
    assert info.returncode == 0, info.stderr
    assert "case case2" in info.stdout and "xi0 = 0.632" in info.stdout
