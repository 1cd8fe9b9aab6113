"""Linear and second-order (Stokes) water-wave theory for the numerical wave flume.

Plain numpy/math, no Taichi.  Everything is in SI units: metres, seconds,
radians, m/s^2.

Notation (as in the paper, Kim, Lee & Jeong 2010, and docs/references.md):

    T      wave period [s]
    sigma  angular frequency 2 pi / T [rad/s]
    d      still-water depth [m]
    k      wavenumber [rad/m], L = 2 pi / k the wavelength [m]
    H      wave height, crest to trough [m]
    L0     deep-water wavelength g T^2 / (2 pi) [m]
    theta  phase k x - sigma t [rad]

Sources (section numbers refer to docs/references.md):

* Linear dispersion sigma^2 = g k tanh(k d), solved by Newton iteration on
  F(x) = x tanh x - D with x = k d, D = sigma^2 d / g, started from Hunt's
  (1979) Pade approximation (docs/references.md 1.1).
* Biesel piston transfer function H/S = 2(cosh 2kd - 1)/(sinh 2kd + 2kd),
  identical to Hughes' (1993) m1 = 4 sinh^2 kd / (sinh 2kd + 2kd)
  (docs/references.md 1.3).
* Second-order Stokes free surface (docs/references.md 1.2; same expression as
  basilisk ``src/test/stokes.h``), and the third-order correction of the dispersion
  relation, sigma^2 = g k tanh(kd) [1 + (ka)^2 (9/8 (alpha^2 - 1)^2 + alpha^2)],
  alpha = coth(kd), a = H/2 (docs/references.md 1.2): a wave of finite height runs faster
  than the linear one of the same period.
* Linear shoaling coefficient Ks = sqrt(c0 / (2 cg)) (docs/references.md 1.4, after
  ``surfpy/tools.py``).
* Evanescent modes sigma^2 = -g k_n tan(k_n d), the surface elevation they make in front
  of a piston, with the propagating wave, and the energy they hold (linear wavemaker theory,
  docs/references.md 1.5).
* Ursell number H L^2 / d^3 (docs/references.md 1.2).
* Miche (1944) limiting wave height H_max = 0.142 L tanh(kd): standard
  textbook steepness limit (e.g. Dean & Dalrymple, *Water Wave Mechanics for
  Engineers and Scientists*; CEM/SPM).  It is not tabulated in docs/references.md;
  its deep-water value H/L0 = 0.142 is quoted in docs/references.md 2.8.
"""

from __future__ import annotations

import math

import numpy as np

#: Gravitational acceleration [m/s^2] used throughout the project.
G = 9.81

# Hunt (1979) Pade coefficients d_1 .. d_9 (docs/references.md 1.1).
_HUNT_D = (0.66667, 0.35550, 0.16084, 0.06320, 0.02174,
           0.00654, 0.00171, 0.00039, 0.00011)

# Above this argument 2x/sinh(2x) is below 1e-300: treat it as 0 (avoids overflow).
_SINH_ARG_MAX = 700.0


def _check_positive(**values):
    """Raise ValueError unless every keyword value is a finite number > 0."""
    for name, value in values.items():
        v = float(value)
        if not (math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be a finite positive number, got {value!r}")


def _return(out):
    """Return a Python float for 0-d results, the numpy array otherwise."""
    out = np.asarray(out, dtype=float)
    return float(out) if out.ndim == 0 else out


def _two_x_over_sinh_two_x(x):
    """2x / sinh(2x) for x > 0 (dimensionless), overflow-safe (-> 0 for large x, -> 1 for x ->
    0)."""
    x = np.asarray(x, dtype=float)
    two_x = 2.0 * x
    safe = np.minimum(two_x, _SINH_ARG_MAX)
    return np.where(two_x < _SINH_ARG_MAX, safe / np.sinh(safe), 0.0)


def angular_frequency(T):
    """Angular frequency sigma = 2 pi / T [rad/s] for the period T [s]."""
    _check_positive(T=T)
    return 2.0 * math.pi / float(T)


def deep_water_wavelength(T, g=G):
    """Deep-water wavelength L0 = g T^2 / (2 pi) [m] for the period T [s].

    Deep-water limit (tanh kd -> 1) of the linear dispersion relation
    (docs/references.md conventions; T = 0.8 s gives L0 = 0.9992 m, the paper's "1.0 m").
    """
    _check_positive(T=T, g=g)
    return g * float(T) ** 2 / (2.0 * math.pi)


def hunt_kd(D):
    """Hunt's (1979) explicit Pade approximation of x = k d [-] (docs/references.md 1.1).

    D = sigma^2 d / g [-] is the deep-water dimensionless depth.  Hunt gives
    c^2 = g d / (D + 1/(1 + sum_n d_n D^n)); with c = sigma/k this is
    (kd)^2 = D (D + 1/(1 + sum_n d_n D^n)).  Relative error about 1e-4 or better;
    used here as the Newton start value.
    """
    D = float(D)
    if not (math.isfinite(D) and D > 0.0):
        raise ValueError(f"D must be a finite positive number, got {D!r}")
    if D > 50.0:            # deep water: the Pade term is < 1e-15 of D, and D**9 could overflow
        return D
    poly = 1.0
    power = 1.0
    for coeff in _HUNT_D:
        power *= D
        poly += coeff * power
    return math.sqrt(D * (D + 1.0 / poly))


def wavenumber_hunt(T, d, g=G):
    """Wavenumber k [rad/m] from Hunt's (1979) explicit approximation (docs/references.md 1.1).

    T: period [s], d: depth [m].  Relative error about 1e-4; use
    :func:`wavenumber` for the exact root.
    """
    _check_positive(T=T, d=d, g=g)
    sigma = 2.0 * math.pi / float(T)
    return hunt_kd(sigma ** 2 * float(d) / g) / float(d)


def wavenumber(T, d, g=G):
    """Wavenumber k [rad/m] solving the linear dispersion relation sigma^2 = g k tanh(k d).

    T: wave period [s] (> 0), d: still-water depth [m] (> 0), g [m/s^2].

    Method (docs/references.md 1.1): with x = k d and D = sigma^2 d / g, Newton iteration on
    F(x) = x tanh x - D, F'(x) = tanh x + x / cosh^2 x, started from Hunt's Pade
    approximation, until the relative Newton step is below 1e-14 (machine
    precision; from Hunt's 1e-4 start this takes 2-3 steps).  F is convex and
    increasing on x > 0, so the iteration converges monotonically after the first
    step.

    Raises ValueError for non-positive (or non-finite) T or d.
    """
    _check_positive(T=T, d=d, g=g)
    T = float(T)
    d = float(d)
    sigma = 2.0 * math.pi / T
    D = sigma ** 2 * d / g
    x = hunt_kd(D)
    for _ in range(50):
        th = math.tanh(x)
        F = x * th - D
        dF = th + x * (1.0 - th * th)   # d/dx (x tanh x) = tanh x + x sech^2 x
        step = F / dF
        x -= step
        if abs(step) <= 1e-14 * x:
            return x / d
    raise RuntimeError(f"dispersion Newton iteration did not converge (T={T}, d={d})")


def wavelength(T, d, g=G):
    """Wavelength L = 2 pi / k [m] from linear dispersion (docs/references.md 1.1). T [s], d [m]."""
    return 2.0 * math.pi / wavenumber(T, d, g)


def phase_speed(T, d, g=G):
    """Phase speed c = sigma / k = L / T [m/s] from linear dispersion. T [s], d [m]."""
    return (2.0 * math.pi / float(T)) / wavenumber(T, d, g)


def group_velocity(T, d, g=G):
    """Linear group velocity cg = (c/2) (1 + 2kd / sinh 2kd) [m/s]. T [s], d [m].

    Standard linear-theory result d(sigma)/dk of sigma^2 = g k tanh(kd); tends to
    c/2 in deep water and to c = sqrt(g d) in shallow water.
    """
    k = wavenumber(T, d, g)
    return _group_velocity((2.0 * math.pi / float(T)) / k, k * float(d))


def group_velocity_of_wavenumber(k, d, g=G):
    """Linear group velocity [m/s] of a wave of wavenumber k [rad/m] in depth d [m]: the
    formula of ``group_velocity`` with sigma = sqrt(g k tanh kd)."""
    return _group_velocity(standing_wave_frequency(k, d, g) / k, k * float(d))


def _group_velocity(c, kd):
    """cg = (c/2) (1 + 2kd / sinh 2kd) from the phase speed c and kd."""
    return 0.5 * c * (1.0 + float(_two_x_over_sinh_two_x(kd)))


def reflected_return_time(x, x_reflector, T, d, ramp_periods):
    """When waves the paddle sends out, reflected at x_reflector, are back at x [s]: the middle
    of the start-up ramp (waves of half the height) leaves the paddle at ramp_periods T / 2 and
    travels out and back at the linear group velocity at depth d."""
    return 0.5 * float(ramp_periods) * float(T) \
        + (2.0 * float(x_reflector) - float(x)) / group_velocity(T, d)


def biesel_height_to_stroke(k, d):
    """Biesel piston transfer function H/S [-] = Hughes' m1 (docs/references.md 1.3).

    H/S = 2 (cosh 2kd - 1) / (sinh 2kd + 2kd) = 4 sinh^2 kd / (sinh 2kd + 2kd) = m1,
    with S the full (peak-to-peak) paddle stroke [m] and H the generated linear
    wave height [m].  k [rad/m], d [m]; numpy arrays allowed.

    Evaluated in the algebraically identical, overflow-safe form
    2 tanh kd / (1 + 2kd / sinh 2kd).  Limits: -> 2 in deep water (kd -> inf),
    -> kd in shallow water (kd -> 0).  (docs/references.md 1.3 quotes the pysurf module as
    saying "-> 1 in deep water"; that is wrong for the full stroke S: the limit is 2.)
    """
    x = np.asarray(k, dtype=float) * np.asarray(d, dtype=float)
    if np.any(~np.isfinite(x)) or np.any(x <= 0.0):
        raise ValueError("k*d must be finite and positive")
    return _return(2.0 * np.tanh(x) / (1.0 + _two_x_over_sinh_two_x(x)))


def stokes2_amplitudes(H, T, d, g=G):
    """First- and second-harmonic amplitudes (a1, a2) [m] of 2nd-order Stokes waves.

    a1 = H / 2 and a2 = (pi H^2 / (8 L)) cosh kd (2 + cosh 2kd) / sinh^3 kd
    (docs/references.md 1.2), with k, L from linear dispersion (unchanged at 2nd order).
    H: wave height [m], T: period [s], d: depth [m].
    """
    _check_positive(H=H, T=T, d=d)
    k = wavenumber(T, d, g)
    L = 2.0 * math.pi / k
    kd = k * float(d)
    a1 = 0.5 * float(H)
    a2 = (math.pi * float(H) ** 2 / (8.0 * L)) * math.cosh(kd) * (2.0 + math.cosh(2.0 * kd)) \
        / math.sinh(kd) ** 3
    return a1, a2


def stokes2_eta(x, t, H, T, d, g=G):
    """Second-order Stokes free-surface elevation eta(x, t) [m] (docs/references.md 1.2).

    eta = (H/2) cos(theta) + a2 cos(2 theta),  theta = k x - sigma t,
    a2 = (pi H^2 / (8 L)) cosh kd (2 + cosh 2kd) / sinh^3 kd.

    x: position [m] measured from the phase origin (the paddle, docs/references.md 1.2 phase
    convention), t: time [s]; both may be numpy arrays and are broadcast.
    H [m], T [s], d [m].  The wave travels in +x.
    """
    a1, a2 = stokes2_amplitudes(H, T, d, g)
    k = wavenumber(T, d, g)
    sigma = 2.0 * math.pi / float(T)
    theta = k * np.asarray(x, dtype=float) - sigma * np.asarray(t, dtype=float)
    return _return(a1 * np.cos(theta) + a2 * np.cos(2.0 * theta))


def shoaling_coefficient(T, d, g=G):
    """Linear shoaling coefficient Ks = sqrt(c0 / (2 cg)) [-] (docs/references.md 1.4, surfpy).

    Converts a deep-water height H0 into the local height H = Ks H0 at depth d [m]
    by conservation of energy flux, with c0 = g T / (2 pi) the deep-water phase
    speed and cg the local group velocity.  T [s].  Ks -> 1 in deep water; Ks < 1
    for kd of about 1-3 (the T = 0.8 s flume).
    """
    c0 = g * float(T) / (2.0 * math.pi)
    return math.sqrt(c0 / (2.0 * group_velocity(T, d, g)))


def ursell_number(H, T, d, g=G):
    """Ursell number Ur = H L^2 / d^3 [-] (docs/references.md 1.2). H [m], T [s], d [m].

    Small Ur (of order 1-10 or less) means Stokes theory is appropriate.
    """
    _check_positive(H=H)
    L = wavelength(T, d, g)
    return float(H) * L ** 2 / float(d) ** 3


def breaking_limit_height(T, d, g=G):
    """Miche (1944) limiting wave height H_max = 0.142 L tanh(kd) [m]. T [s], d [m].

    Standard textbook steepness limit (Miche 1944; e.g. Dean & Dalrymple, SPM/CEM),
    not taken from docs/references.md.  Deep water: H_max / L0 = 0.142 (the limit quoted in
    docs/references.md 2.8); shallow water: H_max / d -> 0.142 * 2 pi = 0.89.
    """
    k = wavenumber(T, d, g)
    return 0.142 * (2.0 * math.pi / k) * math.tanh(k * float(d))


def evanescent_wavenumber(T, d, g=G, n=1):
    """Wavenumber k_n [1/m] of the n-th evanescent mode: sigma^2 = -g k_n tan(k_n d),
    k_n d in ((n - 1/2) pi, n pi); n = 1 is the first (slowest-decaying) mode.

    docs/references.md 1.5.  The paddle's local (non-propagating) modes decay as
    exp(-k_n x) away from the paddle.  T [s], d [m].

    With y = k_n d and D = sigma^2 d / g, the root of -y tan y = D in that interval is
    unique (-y tan y falls monotonically from +inf to 0 there).  It is found by
    bisection on the continuous form f(y) = y sin y + D cos y, whose signs at the two
    ends differ, down to adjacent floating-point numbers.
    """
    _check_positive(T=T, d=d, g=g, n=n)
    sigma = 2.0 * math.pi / float(T)
    D = sigma ** 2 * float(d) / g
    lo, hi = (n - 0.5) * math.pi, n * math.pi
    sign_lo = math.copysign(1.0, lo * math.sin(lo) + D * math.cos(lo))
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        if mid <= lo or mid >= hi:
            break
        if math.copysign(1.0, mid * math.sin(mid) + D * math.cos(mid)) == sign_lo:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi) / float(d)


def piston_evanescent_gain(T, d, x, n_modes=200, g=G):
    """The surface elevation that a piston's evanescent modes make a distance x [m] in front
    of it, per metre of paddle displacement [m/m]: eta_E(x, t) = G(x) X(t) (linear wavemaker
    theory, docs/references.md 1.5).

    G(x) = -(sigma^2 / g) sum_n c_n exp(-k_n x),  c_n = 2 sin(2 k_n d) / (k_n (2 k_n d +
    sin 2 k_n d)), summed over the first n_modes modes (c_n falls as n^-3). The propagating
    wave is in phase with the paddle's velocity, these modes with its displacement: a
    quarter period apart. T [s], d [m], x >= 0 [m].
    """
    if x < 0.0:
        raise ValueError(f"x must be >= 0, got {x}")
    sigma = 2.0 * math.pi / float(T)
    total = 0.0
    for n in range(1, n_modes + 1):
        kn = evanescent_wavenumber(T, d, g, n)
        c = 2.0 * math.sin(2.0 * kn * d) / (kn * (2.0 * kn * d + math.sin(2.0 * kn * d)))
        total += c * math.exp(-kn * x)
    return -sigma ** 2 / g * total


def piston_evanescent_eta(x, t, H, T, d, g=G):
    """The surface elevation [m] the evanescent modes make a distance x [m] in front of a piston
    driven for a wave of height H [m]: G(x) X(t) with X(t) = (S/2) sin(sigma t), S = H / m1
    (``piston_evanescent_gain``; the propagating wave is stokes2_eta's). t [s], numpy arrays
    allowed."""
    half_stroke = 0.5 * float(H) / biesel_height_to_stroke(wavenumber(T, d, g), d)
    return piston_evanescent_gain(T, d, x, g=g) * half_stroke \
        * np.sin(angular_frequency(T) * np.asarray(t, float))


def piston_near_field(T, d, x, n_modes=200, g=G):
    """The first harmonic of the surface a distance x [m] in front of a piston by linear
    wavemaker theory, the propagating wave and the evanescent modes together, against the
    propagating wave alone: (gain, lag) with gain = |amplitude| / (H/2) and lag [rad] its
    phase behind k x, in the convention of analysis.stokes (positive: later than theory).

    With X(t) = (S/2) sin(sigma t) the propagating wave is (H/2) cos(sigma t - k x) and the
    modes add G(x) (S/2) sin(sigma t) (``piston_evanescent_gain``), so in complex amplitudes
    eta / (H/2) = exp(-i k x) - i G(x) / m1 (docs/references.md 1.5). The modes are in
    quadrature with the wave at the paddle only; the wave's phase turns by k x while they
    decay, so at k x near pi/2 they add to it (T = 0.8 s, d = 0.4 m: gain 1.098 at 0.2 m).
    """
    k = wavenumber(T, d, g)
    A = complex(math.cos(k * x), -math.sin(k * x)) \
        - 1j * piston_evanescent_gain(T, d, x, n_modes, g) / biesel_height_to_stroke(k, d)
    return abs(A), math.remainder(-math.atan2(A.imag, A.real) - k * x, 2.0 * math.pi)


def piston_energy_heights(T, d, x, n_modes=80, n_z=2001, g=G):
    """The waves' energy per metre of flume at distances x [m] (array) in front of a piston,
    period-averaged, by linear wavemaker theory (propagating wave plus evanescent modes), as
    energy heights against the propagating wave's E0 = rho g H^2 / 8: (H_E, H_KE, H_PE) arrays,
    H_E = sqrt(E / E0), H_KE = sqrt(KE / (E0/2)), H_PE = sqrt(PE / (E0/2)) (the measures of
    analysis.wave_energy; all 1 for the propagating wave alone).

    The potential phi = sum_n a_n f_n(z) exp(i kappa_n x) (docs/references.md 1.5: f_0 =
    cosh k(z+d), kappa_0 = k; f_n = cos k_n(z+d), kappa_n = i k_n), a_n from projecting the
    paddle's uniform velocity on the orthogonal f_n; KE = (rho/4) int |grad phi|^2 dz by the
    trapezoid rule on n_z levels, PE = (rho g / 4) |eta|^2. x must be > 0: the modes' sum for
    the velocity converges as exp(-k_n x), slowly at the paddle itself (the defaults against
    400 modes on 8,001 levels: 4e-7 from x = 0.02 d, T = 0.8 s, d = 0.4 m).
    """
    x = np.atleast_1d(np.asarray(x, float))
    if np.any(x <= 0.0):
        raise ValueError("x must be > 0: the modes' velocity sum does not converge at the paddle")
    sigma, k = angular_frequency(T), wavenumber(T, d, g)
    z = np.linspace(-float(d), 0.0, n_z)
    kn = np.array([evanescent_wavenumber(T, d, g, n) for n in range(1, n_modes + 1)])
    kappa = np.concatenate([[k], 1j * kn])
    f = np.vstack([np.cosh(k * (z + d)), np.cos(kn[:, None] * (z + d))])
    fz = np.vstack([k * np.sinh(k * (z + d)), -kn[:, None] * np.sin(kn[:, None] * (z + d))])
    U0 = 0.5 * sigma  # per metre of half-stroke S/2: everything below is relative
    a = U0 * np.trapezoid(f, z, axis=1) / np.trapezoid(f * f, z, axis=1) / (1j * kappa)
    e = np.exp(1j * np.outer(x, kappa)) * a  # (x, mode)
    phi_x, phi_z = (1j * kappa * e) @ f, e @ fz
    eta = (1j * sigma / g) * (e @ f[:, -1])
    half_H = 0.5 * biesel_height_to_stroke(k, d)  # the propagating wave's H/2 per S/2
    E0_half = g * half_H ** 2 / 4  # (rho = 1) E0 / 2 = rho g (H/2)^2 / 4
    KE = 0.25 * np.trapezoid(np.abs(phi_x) ** 2 + np.abs(phi_z) ** 2, z, axis=1)
    PE = 0.25 * g * np.abs(eta) ** 2
    return np.sqrt((KE + PE) / (2 * E0_half)), np.sqrt(KE / E0_half), np.sqrt(PE / E0_half)


def third_order_wavenumber(H, T, d, g=G):
    """Wavenumber [rad/m] of a Stokes wave of height H [m] and period T [s] at depth d [m] by
    the third-order dispersion relation (module docstring), a = H/2; below the linear one, so
    that the wave leads a linear wave by (k - k3) x at distance x."""
    _check_positive(H=H, T=T, d=d)
    sigma2, a = angular_frequency(T) ** 2, 0.5 * float(H)

    def residual(k):
        alpha = 1.0 / math.tanh(k * d)
        return g * k * math.tanh(k * d) * (1.0 + (k * a) ** 2 * (
            9.0 / 8.0 * (alpha**2 - 1.0) ** 2 + alpha**2)) - sigma2

    k1 = float(wavenumber(T, d, g))
    lo, hi = 0.5 * k1, k1  # the correction only lowers k; bisection, robust and exact enough
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if residual(mid) < 0 else (lo, mid)
    return 0.5 * (lo + hi)


def standing_wave_frequency(k, d, g=G):
    """Angular frequency sigma = sqrt(g k tanh kd) [rad/s] of a linear standing wave of
    wavenumber k [rad/m] in depth d [m] (the dispersion relation of docs/references.md 1.1)."""
    _check_positive(k=k, d=d, g=g)
    return math.sqrt(g * k * math.tanh(k * d))


def standing_wave_velocity(pos, a, k, d, g=G):
    """Velocity [m/s] at points pos (N x 2, x from a wall, y from the bed) of the linear
    standing wave eta = a cos(kx) sin(sigma t) at t = 0, when the surface is flat and the
    water moves fastest (docs/references.md 1.8): from the potential
    phi = a sigma / (k sinh kd) cosh(ky) cos(kx) cos(sigma t),
    u = - a sigma cosh(ky) sin(kx) / sinh kd,  v = a sigma sinh(ky) cos(kx) / sinh kd.
    Walls at x = 0 and at any multiple of pi / k see no normal velocity."""
    sigma = standing_wave_frequency(k, d, g)
    x, y = np.asarray(pos, float).T
    s = a * sigma / math.sinh(k * d)
    return np.column_stack([-s * np.cosh(k * y) * np.sin(k * x),
                            s * np.sinh(k * y) * np.cos(k * x)])
