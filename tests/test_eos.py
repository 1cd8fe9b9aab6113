"""The Tait equation of state (eos.py, paper eq. 8)."""

import numpy as np

from taichi_sph import eos


def test_round_trip(taichi_cpu):
    """density(pressure(rho)) = rho over the weakly-compressible range 0.9-1.1 rho0; p(rho0) = 0;
    B = c0^2 rho0 / 7. The session runs Taichi in f32 (the solver's default), whose round-off
    (6e-8) the 7th power and root amplify to ~1e-6: that is the tolerance."""
    ti = taichi_cpu
    rho0, c0 = 1000.0, 20.0
    B = eos.tait_B(c0, rho0)
    assert B == c0 * c0 * rho0 / 7
    rho = np.linspace(900.0, 1100.0, 201)
    r_f, p_f, back_f = (ti.field(ti.f64, len(rho)) for _ in range(3))
    r_f.from_numpy(rho)

    @ti.kernel
    def evaluate():
        for i in r_f:
            p_f[i] = eos.pressure(r_f[i], rho0, B)
            back_f[i] = eos.density(p_f[i], rho0, B)

    evaluate()
    p = p_f.to_numpy()
    np.testing.assert_allclose(back_f.to_numpy(), rho, rtol=2e-6)
    np.testing.assert_allclose(p, B * ((rho / rho0) ** 7 - 1), rtol=1e-5, atol=1e-6 * B)
    assert abs(p[100]) < 1e-6 * B  # rho = rho0
