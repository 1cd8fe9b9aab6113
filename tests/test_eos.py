"""The Tait equation of state (sph/eos.py, paper eq. 8), compiled into a kernel and in numpy."""

import numpy as np

from taichi_sph.sph import eos


def test_round_trip(taichi_cpu):
    """density(pressure(rho)) = rho over the weakly-compressible range 0.9-1.1 rho0; p(rho0) = 0;
    B = c0^2 rho0 / 7. The session runs Taichi in f32 (the solver's default), whose round-off
    (6e-8) the 7th power and root amplify to ~1e-6: that is the tolerance."""
    ti = taichi_cpu
    rho0, c0 = 1000.0, 20.0
    B = eos.tait_B(c0, rho0)
    assert c0 * c0 * rho0 / 7 == B
    rho = np.linspace(900.0, 1100.0, 201)
    r_f, p_f, back_f = (ti.field(ti.f64, len(rho)) for _ in range(3))
    r_f.from_numpy(rho)
    pressure, density = ti.func(eos.pressure), ti.func(eos.density)

    @ti.kernel
    def evaluate():
        for i in r_f:
            p_f[i] = pressure(r_f[i], rho0, B)
            back_f[i] = density(p_f[i], rho0, B)

    evaluate()
    p = p_f.to_numpy()
    np.testing.assert_allclose(back_f.to_numpy(), rho, rtol=2e-6)
    np.testing.assert_allclose(p, B * ((rho / rho0) ** 7 - 1), rtol=1e-5, atol=1e-6 * B)
    assert abs(p[100]) < 1e-6 * B  # rho = rho0


def test_numpy_round_trip():
    """The same two functions on numpy arrays (float64, as the initial state uses them): the
    round trip is exact to float64 round-off amplified by the 7th power, 1e-12."""
    rho0, B = 1000.0, 1000.0 * 20.0**2 / 7
    rho = np.linspace(900.0, 1100.0, 201)
    np.testing.assert_allclose(eos.density(eos.pressure(rho, rho0, B), rho0, B), rho, rtol=1e-12)
