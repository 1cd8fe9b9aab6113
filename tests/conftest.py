"""Shared fixtures: Taichi on its CPU backend, started once per test session."""

import pytest


@pytest.fixture(scope="session")
def taichi_cpu():
    """ti.init on the CPU with a fixed thread count, so runs are bitwise reproducible."""
    from taichi_sph.run.backend import init_taichi

    init_taichi("cpu", threads=2, precision="f32")
    import taichi as ti

    return ti


@pytest.fixture(scope="session")
def run_small(taichi_cpu, tmp_path_factory):
    """Run a built-in case (with overrides) once per session and cache its run directory."""
    from taichi_sph import load_case, simulate

    cache = {}

    def run(case, *overrides, render=False):
        key = (case, overrides, render)
        if key not in cache:
            out = tmp_path_factory.mktemp(case)
            cfg = load_case(case, list(overrides))
            cache[key] = (out, simulate(cfg, out, render=render).read_summary(), cfg)
        return cache[key]

    return run


@pytest.fixture(params=("symplectic_euler", "leapfrog"))
def integrator(request):
    """Run a test with each time integrator: the case override that picks it, named even for
    a case's default (the wave cases run leapfrog, the others symplectic Euler)."""
    return (f'numerics.integrator="{request.param}"',)
