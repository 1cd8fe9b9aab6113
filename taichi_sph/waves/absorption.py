"""Active wave absorption at the piston (plain Python): the paddle moves so as to make the
target waves and, at the same time, to swallow the waves that come back to it, instead of
reflecting them into the flume again.

The piston's linear transfer (Biesel, docs/references.md 1.3) says that a paddle velocity U
sends out a wave eta = (m1 / sigma) U. A wave eta_R arriving at the paddle would be reflected
whole by a paddle that ignores it; a paddle that adds the velocity

    U_c = - (sigma / m1) eta_R

sends out -eta_R on top of its target wave and so cancels that reflection: the time-domain
absorption of Schaffer & Klopman (2000) for a narrow band around sigma, the form DualSPHysics'
AWAS uses (Altomare et al. 2017), docs/references.md 1.6.

eta_R is what the paddle sees beyond what it makes. We take the surface elevation eta_m
measured a distance s = 2h in front of the paddle (where the kernel sum is not cut by it) and
subtract the
elevation the paddle made there before any wave came back: one period of eta_m, averaged over
the periods between the end of the ramp (plus one period) and the first return of reflected
waves, as a periodic reference. This subtracts the evanescent modes and whatever the SPH paddle
makes differently from theory, which a theoretical reference would leave in eta_R and the
paddle would then try to cancel. Before the reference is complete nothing is corrected.

The correction's own waves are not in the reference: besides the propagating wave that
cancels the reflection, the moving paddle makes evanescent modes, which at s are not yet gone
(linear wavemaker theory, docs/references.md 1.5): eta_E = G(s) X_c, in phase with the
correction's displacement X_c, a quarter period from its velocity. G(s) X_c is subtracted
from eta_R. Left in, it is fed back a quarter period out of phase with the wave it should
cancel: at s = 0.064 m (2h at dx = 0.016 m, d = 0.4 m, T = 0.8 s) G / m1 = 0.24 of it (the
propagating wave is m1 X_c), and in the loop (which sees its own residual too) about
G / (2 m1) = 12 % of every returning wave would stay in the flume.

A returning wave passes the measuring point s / c before it reaches the paddle (c = sigma / k,
the phase speed): the correction uses eta_R measured that much earlier, so that it meets the
wave at the paddle in phase. Used at once, it would lead the wave by k s (0.4 rad at
dx = 0.016 m) and leave a fifth of the reflection in the flume (the residual of a phase
error phi is 2 sin(phi / 2) of it).

eta_R goes through a half-period comb, (eta_R(t) - eta_R(t - T/2)) / 2: a wave of the
paddle's period (and its odd harmonics) passes unchanged and in phase, while the mean level
and the even harmonics are removed. A set-down or a slow seiche would otherwise push the
paddle steadily one way, and in front of a reflecting wall the incident and reflected waves
make a second harmonic together that is bound to neither: fed to the linear correction, it
was answered as if it were a returning wave. In the closed flume's steep standing wave
(H = 0.08 m, 2H / L = 0.16) the incident height sank to 0.66 of the target over the last 8
periods with the mean of the last period removed, the filter before the comb, and holds at
0.97 with the comb (docs/waves.md). The correction starts once a period of eta_R is there.
Two more filters keep the paddle in place: a drift term -X_c / (5 T) pulls the accumulated
correction X_c back to zero, and the correction's gain rises smoothly over its first two
periods (started at full gain on a wave already there, the integral of U_c jumped: the
paddle's mean position moved by two thirds of its stroke and set the closed flume of
`reflecting_wall` sloshing). The correction is updated at every sample of the run's gauges
and held linear in between (so the paddle's acceleration stays finite).
"""

from __future__ import annotations

import math

import numpy as np

from .theory import piston_evanescent_gain
from .wavemaker import ramp

DRIFT_PERIODS = 5.0  #: time constant of the pull of the paddle back to its target path [T]
START_PERIODS = 2.0  #: the correction's gain rises smoothly over this many periods [T]


class AbsorbingPaddle:
    """A piston wavemaker (``PistonWavemaker``) with active absorption; it moves as the target
    plus the correction, and ``feedback`` gives it each new measurement.

    t_learn = (t0, t1): the window whose periods make the reference elevation at the paddle
    (after the ramp, before reflected waves come back); ahead: the distance s in front of
    the paddle where the surface is measured [m].
    """

    def __init__(self, target, t_learn: tuple[float, float], dt_sample: float,
                 ahead: float = 0.0):
        self.target = target
        self.ahead = float(ahead)
        self.delay = self.ahead * target.k / target.sigma  # s / c
        self.evanescent = piston_evanescent_gain(target.T, target.d, self.ahead, g=target.g)
        self.gain = target.sigma / target.m1
        self.t_learn = (float(t_learn[0]), float(t_learn[1]))
        self.dt_sample = float(dt_sample)
        self.n_phase = max(8, int(round(target.T / self.dt_sample)))
        self.ref_sum = np.zeros(self.n_phase)
        self.ref_count = np.zeros(self.n_phase)
        self.recent = []  # (t, eta_R) of the last period, for the comb
        self.t_k, self.U_k, self.U_next, self.X_k = 0.0, 0.0, 0.0, 0.0
        self.eta_R = math.nan  # the returning wave the correction now cancels [m]

    def __getattr__(self, name):  # H, T, d, sigma, m1, stroke, amplitude2 ... of the target
        return getattr(self.target, name)

    def _phase(self, t: float) -> int:
        return int(math.floor((t % self.T) / self.T * self.n_phase + 0.5)) % self.n_phase

    @property
    def learned(self) -> bool:
        return bool(np.all(self.ref_count > 0))

    def _U_c(self, t):
        s = np.clip((np.asarray(t, float) - self.t_k) / self.dt_sample, 0.0, 1.0)
        return self.U_k + s * (self.U_next - self.U_k)

    def _X_c(self, t):
        """X_c(t) = X_k + integral of U_c from t_k (U_c linear over one sample, then held)."""
        tau = np.clip(np.asarray(t, float) - self.t_k, 0.0, None)
        rising = np.minimum(tau, self.dt_sample)
        return (self.X_k + self.U_k * tau + 0.5 * (self.U_next - self.U_k) * rising**2
                / self.dt_sample + (self.U_next - self.U_k) * (tau - rising))

    def kinematics(self, t):
        """(X, U, dU/dt) of the target plus the correction (the piston's ``kinematics``)."""
        X, U, A = self.target.kinematics(t)
        inside = (np.asarray(t, float) - self.t_k) < self.dt_sample
        return (X + self._X_c(t), U + self._U_c(t),
                A + np.where(inside, (self.U_next - self.U_k) / self.dt_sample, 0.0))

    def position(self, t):
        return self.kinematics(t)[0]

    def velocity(self, t):
        return self.kinematics(t)[1]

    def acceleration(self, t):
        return self.kinematics(t)[2]

    def feedback(self, t: float, eta_measured: float) -> None:
        """A new measurement eta_m at time t (a sample of the run's gauges)."""
        self.X_k, self.U_k, self.t_k = float(self._X_c(t)), float(self._U_c(t)), float(t)
        self.eta_R = math.nan
        phase = self._phase(t)
        if self.t_learn[0] <= t <= self.t_learn[1] and math.isfinite(eta_measured):
            self.ref_sum[phase] += eta_measured
            self.ref_count[phase] += 1
        if t <= self.t_learn[1] or not self.learned or not math.isfinite(eta_measured):
            self.U_next = self.U_k
            return
        eta_R = (eta_measured - self.ref_sum[phase] / self.ref_count[phase]
                 - self.evanescent * self.X_k)  # less the correction's own local modes
        full = bool(self.recent) and self.recent[0][0] <= t - self.T + 0.5 * self.dt_sample
        self.recent = [(tr, e) for tr, e in self.recent if tr > t - self.T] + [(t, eta_R)]
        if not full:  # a period of eta_R first: the comb reaches T/2 + s/c back
            self.U_next = self.U_k
            return
        tr, er = np.array(self.recent).T
        t_p = t - self.delay  # what was measured then is at the paddle now
        self.eta_R = 0.5 * float(np.interp(t_p, tr, er) - np.interp(t_p - 0.5 * self.T, tr, er))
        started = ramp(t - self.t_learn[1] - self.T, START_PERIODS * self.T)[0]
        self.U_next = -started * self.gain * self.eta_R - self.X_k / (DRIFT_PERIODS * self.T)

    def state(self) -> dict:
        """What a checkpoint keeps, to resume the correction exactly."""
        recent = np.array(self.recent, float).reshape(-1, 2)
        return {"absorb_ref_sum": self.ref_sum, "absorb_ref_count": self.ref_count,
                "absorb_recent": recent,
                "absorb_k": np.array([self.t_k, self.U_k, self.U_next, self.X_k])}

    def restore(self, state: dict) -> None:
        self.ref_sum = np.array(state["absorb_ref_sum"], float)
        self.ref_count = np.array(state["absorb_ref_count"], float)
        self.recent = [tuple(r) for r in np.asarray(state["absorb_recent"], float)]
        self.t_k, self.U_k, self.U_next, self.X_k = (float(v) for v in state["absorb_k"])
