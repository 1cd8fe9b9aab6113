"""The initial particles of a flume or tank (case/geometry.py, plain numpy): the water they
stand for is the water the case asks for."""

import numpy as np
import pytest

from taichi_sph.case import geometry
from taichi_sph.case.loading import load_case


@pytest.mark.parametrize("dx", [0.016, 0.011, 0.0055])
def test_rows_fill_the_still_water_depth(dx):
    """The lattice's rows fill the depth d = 0.4 m exactly, whether or not d is a whole number
    of dx: the top row stands half a row spacing below d, the bottom row half one above the
    bed, and the particles' area (dx x row spacing) times their number over the flat bed is d
    times its length. Rows dx apart held 0.396 m at dx = 0.011 m; the row spacing stays within
    dx / 2 / rows of dx. Tolerance 1e-9 m: floating-point rounding of the lattice."""
    cfg = load_case("stokes", [f"numerics.dx={dx}"])
    setup = geometry.build(cfg)
    d = cfg["geometry"]["water_depth"]
    y = np.unique(np.round(setup.fluid_pos[:, 1], 12))
    dy = setup.row_spacing
    rows = len(y)
    assert rows == round(d / dx)
    assert abs(dy - dx) <= dx / 2 / rows + 1e-12
    assert y[0] == pytest.approx(dy / 2, abs=1e-9)
    assert y[-1] + dy / 2 == pytest.approx(d, abs=1e-9)
    np.testing.assert_allclose(np.diff(y), dy, atol=1e-9)


def test_whole_rows_keep_the_square_lattice():
    """Where d is whole dx (the shipped cases) the rows stay exactly dx apart: the lattice
    and the masses are those of a square lattice, bit for bit."""
    for case in ("stokes", "case2", "standing_wave", "still_water"):
        cfg = load_case(case)
        setup = geometry.build(cfg)
        assert setup.particle_area == cfg["numerics"]["dx"] ** 2, case


def test_preflight_names_the_row_spacing(capsys):
    """`taichi-sph info` says when the rows are not dx apart (0.4 m / 36 rows at dx = 0.011 m),
    and says nothing of rows when they are."""
    from taichi_sph.run.preflight import print_preflight

    print_preflight(load_case("stokes", ["numerics.dx=0.011"]), measure=False)
    assert "rows 0.011111 m apart to fill the depth" in capsys.readouterr().out
    print_preflight(load_case("stokes"), measure=False)
    assert "rows" not in capsys.readouterr().out
