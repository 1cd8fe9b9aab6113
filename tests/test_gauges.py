"""Free-surface gauges (analysis/surface.py; gauges.csv in rundir.py): the kernel-weighted
fluid fraction crossing 1/2."""

import numpy as np

from taichi_sph.analysis.surface import free_surface
from taichi_sph.case.geometry import lattice
from taichi_sph.rundir import GaugeWriter, read_gauges

DX = 0.01
H = 1.3 * DX


def test_free_surface_of_still_block():
    """A still block on a square lattice whose top row is at y = d - dx/2 has its surface at
    y = d: phi is 1/2 there by symmetry of the lattice about y = d (the lattice kernel sum is
    1 to well under 1 %); the tolerance dx/4 allows that and the dx/8 search grid. Where no
    particle is within 2h the surface is NaN."""
    d = 0.3
    pos = lattice(0.0, 1.0, 0.0, d, DX)
    assert np.isclose(pos[:, 1].max(), d - DX / 2)
    xs = np.linspace(0.1, 0.9, 41)  # more than 2h from the block's sides
    for h in (1.3 * DX, 1.5 * DX):
        eta = free_surface(pos, DX, xs, h=h)
        assert np.all(np.abs(eta - d) < DX / 4), (h, eta - d)
    far = free_surface(pos, DX, [1.5, -0.5], h=H)
    assert np.all(np.isnan(far))


def test_free_surface_follows_a_step():
    """Two blocks of depth 0.2 and 0.3 side by side: eta is each block's depth away from
    the step (within dx/4, as above)."""
    pos = np.concatenate([lattice(0.0, 0.5, 0.0, 0.2, DX), lattice(0.5, 1.0, 0.0, 0.3, DX)])
    eta = free_surface(pos, DX, [0.2, 0.3, 0.7, 0.8], h=H)
    assert np.all(np.abs(eta - [0.2, 0.2, 0.3, 0.3]) < DX / 4)


def test_spray_is_not_surface():
    """A lone particle or a pair of spray above still water changes nothing: its fluid
    fraction (V W(0) = 0.27 per particle) stays below 1/2, and the surface is the top of the
    water connected to the bed."""
    d = 0.3
    pos = lattice(0.0, 1.0, 0.0, d, DX)
    spray = np.array([[0.5, 0.45], [0.505, 0.452], [0.3, 0.5]])
    eta = free_surface(np.concatenate([pos, spray]), DX, [0.3, 0.5], h=H)
    assert np.all(np.abs(eta - d) < DX / 4)


def test_gauge_file_round_trip(tmp_path):
    """gauges.csv holds eta = surface - still water level per gauge, and reads back."""
    d = 0.3
    pos = lattice(0.0, 1.0, 0.0, d, DX)
    w = GaugeWriter(tmp_path / "gauges.csv", ["g1", "g2"])
    for t in (0.0, 0.01):
        w.write(t, free_surface(pos, DX, [0.3, 0.6], h=H) - d)
    t, names, eta = read_gauges(tmp_path / "gauges.csv")
    assert names == ["g1", "g2"] and np.allclose(t, [0.0, 0.01])
    assert np.abs(eta).max() < DX / 4
