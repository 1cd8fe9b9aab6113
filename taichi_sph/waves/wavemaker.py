"""Piston wavemaker motion: Hughes (1993) second-order paddle law with a smooth start.

Plain numpy, no Taichi.  SI units throughout (m, s, rad).

The paddle is a vertical piston whose rest position is x = 0; the fluid lies on
the +x side and X(t) > 0 means the paddle has moved into the fluid.  The paper
(Kim, Lee & Jeong 2010, eq. 10; see docs/references.md 0) uses the second-order
piston motion of Madsen (1971) as given by Hughes (1993) (docs/references.md 1.4):

    X0(t) = H/(2 m1) sin(sigma t)
          + H^2/(32 d) (3 cosh kd / sinh^3 kd - 2/m1) sin(2 sigma t),
    m1    = 4 sinh^2 kd / (sinh 2kd + 2kd)   (= Biesel's H/S, docs/references.md 1.3),

with k from sigma^2 = g k tanh(kd) (docs/references.md 1.1), H the target height at the
paddle depth d and sigma = 2 pi / T.  For T = 0.8 s (kd ~ 2-3) the bracket is
negative, so the second-harmonic term is small and in anti-phase (docs/references.md 1.4).

To avoid exciting transients and free second harmonics (docs/references.md 1.4, "Ramp")
the motion is multiplied by a C1-smooth ramp over t_ramp = ramp_periods * T:

    r(t) = 0                              t <= 0
    r(t) = 0.5 (1 - cos(pi t / t_ramp))   0 < t < t_ramp
    r(t) = 1                              t >= t_ramp

so X(t) = r(t) X0(t).  Velocity and acceleration are the exact analytic
derivatives (product rule): U = r' X0 + r X0', A = r'' X0 + 2 r' X0' + r X0''.
r'' (hence A) jumps at t = 0 and t = t_ramp; X and U are continuous everywhere.
"""

from __future__ import annotations

import math

import numpy as np

from .theory import G, biesel_height_to_stroke, wavenumber


def first_order_amplitude(H, m1):
    """First-harmonic paddle amplitude H / (2 m1) [m] (paper eq. 10; docs/references.md 1.3-1.4).

    H: target wave height [m]; m1: Hughes' m1 = Biesel H/S [-].  Equals half the
    linear (Biesel) stroke S/2.
    """
    return float(H) / (2.0 * float(m1))


def second_order_amplitude(H, k, d):
    """Second-harmonic paddle amplitude [m] of the Hughes (1993) piston law (paper eq. 10).

    H^2/(32 d) (3 cosh kd / sinh^3 kd - 2/m1), m1 = 4 sinh^2 kd / (sinh 2kd + 2kd)
    (docs/references.md 1.4).  H [m], k [rad/m], d [m].  Negative for kd > 1.157; tends to
    3 H^2 / (32 k^3 d^4) as kd -> 0 (docs/references.md 1.4 check 1) and to -H^2/(32 d)
    in deep water (m1 -> 2; docs/references.md 1.4's "-H^2/(16 d)" is a slip).
    """
    kd = float(k) * float(d)
    m1 = biesel_height_to_stroke(k, d)
    return float(H) ** 2 / (32.0 * float(d)) * (3.0 * math.cosh(kd) / math.sinh(kd) ** 3 - 2.0 / m1)


def ramp(t, t_ramp):
    """Smooth start r(t) and its derivatives (r, dr/dt [1/s], d2r/dt2 [1/s^2]).

    r = 0.5 (1 - cos(pi t / t_ramp)) for 0 < t < t_ramp, 0 for t <= 0, 1 for
    t >= t_ramp (C1-smooth; docs/references.md 1.4 recommends a 2-3 period ramp).
    t [s] may be an array; t_ramp [s] <= 0 means no ramp (r = 1 for all t).
    """
    t = np.asarray(t, dtype=float)
    if t_ramp <= 0.0:
        return np.ones_like(t), np.zeros_like(t), np.zeros_like(t)
    w = math.pi / t_ramp
    inside = (t > 0.0) & (t < t_ramp)
    phase = w * np.clip(t, 0.0, t_ramp)
    r = np.where(inside, 0.5 * (1.0 - np.cos(phase)), np.where(t >= t_ramp, 1.0, 0.0))
    dr = np.where(inside, 0.5 * w * np.sin(phase), 0.0)
    d2r = np.where(inside, 0.5 * w * w * np.cos(phase), 0.0)
    return r, dr, d2r


def _as_output(a):
    """Python float for a 0-d array, the array otherwise."""
    return float(a) if np.ndim(a) == 0 else a


class PistonWavemaker:
    """Second-order (Hughes 1993) piston paddle of the paper's eq. 10, with a smooth ramp.

    Parameters
    ----------
    H : float
        Target wave height at the paddle [m] (the local height at depth d, not
        the deep-water H0; convert with ``wave_theory.shoaling_coefficient``).
    T : float
        Wave period [s].
    d : float
        Still-water depth at the paddle [m].
    ramp_periods : float
        Length of the start-up ramp in wave periods (default 3; 0 = no ramp).
    order : int
        2 (default) for the full eq. 10; 1 drops the second harmonic (pure
        linear Biesel motion).
    g : float
        Gravity [m/s^2].

    Attributes
    ----------
    k : wavenumber [rad/m] (linear dispersion, docs/references.md 1.1)
    sigma : angular frequency 2 pi / T [rad/s]
    m1 : Hughes' m1 = Biesel H/S [-] (docs/references.md 1.3)
    amplitude1 : H / (2 m1) [m]
    amplitude2 : second-harmonic amplitude [m] (negative for T = 0.8 s at
        d = 0.3-0.5 m); 0.0 when order = 1
    t_ramp : ramp duration ramp_periods * T [s]
    stroke : peak-to-peak paddle excursion over one steady (post-ramp) period [m],
        from the sampled steady motion X0(t)
    """

    #: Samples per period used to measure the stroke (relative sampling error
    #: below pi^2 / (2 N^2) ~ 1e-8 of the amplitude).
    STROKE_SAMPLES = 20000

    def __init__(self, H, T, d, ramp_periods=3.0, order=2, g=G):
        for name, value in (("H", H), ("T", T), ("d", d)):
            if not (math.isfinite(float(value)) and float(value) > 0.0):
                raise ValueError(f"{name} must be a finite positive number, got {value!r}")
        if order not in (1, 2):
            raise ValueError(f"order must be 1 or 2, got {order!r}")
        if not (math.isfinite(float(ramp_periods)) and float(ramp_periods) >= 0.0):
            raise ValueError(f"ramp_periods must be >= 0, got {ramp_periods!r}")
        self.H = float(H)
        self.T = float(T)
        self.d = float(d)
        self.g = float(g)
        self.order = int(order)
        self.ramp_periods = float(ramp_periods)
        self.t_ramp = self.ramp_periods * self.T
        self.sigma = 2.0 * math.pi / self.T
        self.k = wavenumber(self.T, self.d, self.g)
        self.m1 = biesel_height_to_stroke(self.k, self.d)
        self.amplitude1 = first_order_amplitude(self.H, self.m1)
        self.amplitude2 = second_order_amplitude(self.H, self.k, self.d) if self.order == 2 else 0.0
        ts = np.linspace(0.0, self.T, self.STROKE_SAMPLES + 1)
        x0 = self.steady_position(ts)
        self.stroke = float(np.max(x0) - np.min(x0))

    # --- steady (un-ramped) motion X0 and its exact derivatives -------------
    def _steady(self, t):
        """(X0 [m], dX0/dt [m/s], d2X0/dt2 [m/s^2]) of eq. 10 without the ramp."""
        t = np.asarray(t, dtype=float)
        s, a1, a2 = self.sigma, self.amplitude1, self.amplitude2
        s1, c1 = np.sin(s * t), np.cos(s * t)
        s2, c2 = np.sin(2.0 * s * t), np.cos(2.0 * s * t)
        x = a1 * s1 + a2 * s2
        v = a1 * s * c1 + 2.0 * s * a2 * c2
        a = -a1 * s * s * s1 - 4.0 * s * s * a2 * s2
        return x, v, a

    def steady_position(self, t):
        """Un-ramped paddle position X0(t) [m] of eq. 10 (t [s], array allowed)."""
        return _as_output(self._steady(t)[0])

    # --- ramped motion, as used by the simulation ----------------------------
    def kinematics(self, t):
        """Paddle position X = r X0 [m], velocity U = r' X0 + r X0' [m/s] and acceleration
        r'' X0 + 2 r' X0' + r X0'' [m/s^2] at t [s] (exact, product rule), from one
        evaluation of the ramp and of X0: the solver asks for all three every step."""
        r, dr, d2r = ramp(t, self.t_ramp)
        x0, v0, a0 = self._steady(t)
        return (_as_output(r * x0), _as_output(dr * x0 + r * v0),
                _as_output(d2r * x0 + 2.0 * dr * v0 + r * a0))

    def position(self, t):
        """Paddle position X(t) = r(t) X0(t) [m]; t [s], scalar or array."""
        return self.kinematics(t)[0]

    def velocity(self, t):
        """Paddle velocity U = dX/dt [m/s]."""
        return self.kinematics(t)[1]

    def acceleration(self, t):
        """Paddle acceleration d2X/dt2 [m/s^2]."""
        return self.kinematics(t)[2]

    def __repr__(self):
        return (f"PistonWavemaker(H={self.H}, T={self.T}, d={self.d}, "
                f"ramp_periods={self.ramp_periods}, order={self.order})")
