"""A damping zone at the far end of a flume without a beach, so that waves are absorbed
instead of reflected back to the gauges.

Inside [x_start, x_end] the velocity relaxes towards zero at the rate
gamma(x) = gamma_max ((x - x_start) / (x_end - x_start))^2, integrated implicitly,
u <- u / (1 + dt gamma), which is stable for any dt. The quadratic ramp keeps the change of
impedance gradual so that the zone itself reflects little (as the damping zones of
DualSPHysics and the sponge layers of Boussinesq models do).
"""

import taichi as ti


@ti.func
def damping_rate(x, x_start, x_end, gamma_max):
    """gamma(x) [1/s]; zero outside the zone."""
    gamma = 0.0
    if x > x_start:
        s = ti.min((x - x_start) / (x_end - x_start), 1.0)
        gamma = gamma_max * s * s
    return gamma
