"""Linearised pure pursuit on a straight line, analysed with python-control (seed section 5).

A unicycle at constant speed ``v`` follows the x axis. With ``e`` the lateral offset [m] and
``psi`` the heading error [rad], the kinematics linearise to ``de/dt = v·psi``,
``dpsi/dt = w``. The target point at lookahead ``L`` on the line lies at robot-frame
``y ≈ −(e + L·psi)``, so a law ``w = g·2y/L²`` closes the loop with

    w = −k_e·e − k_psi·psi,   k_e = 2g/L²,  k_psi = 2g/L,

where ``g = v`` for the textbook law (Coulter 1992, ``w = v·κ``, ``κ = 2y/L²``) and ``g = 1``
for the seed's node (``yaw = 2*dy/L**2``, section 5.4, figure 5.9). Hence

    textbook: e'' + (2v/L)e' + (2v²/L²)e = 0  ->  wn = √2·v/L, zeta = 1/√2,
    seed law: e'' + (2/L)e'  + (2v/L²)e  = 0  ->  wn = √(2v)/L, zeta = 1/√(2v).

This module is the only one in ppbook that imports python-control (``import control``).
Every function returns a frozen result object with ``.plot(ax=None)``.

>>> m = pure_pursuit_linear_model(0.22, 0.2)
>>> round(m.zeta, 4), round(m.wn, 4)
(0.7071, 1.5556)
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .controllers import LAWS  # ("textbook", "seed"): w = v·2y/L² and the seed's w = 2y/L²
from .controllers import law_gain, pursuit_curvature  # the one pure pursuit law
from .errors import ParameterError, require
from .robot import RobotParams as _BURGER  # the Burger's limits: the default speed and yaw rate

SETTLING_BAND = 0.02
"""Settling band: |e| stays within 2 % of the initial offset [fraction]."""


def _check_model_inputs(v, lookahead, law):
    require(isinstance(law, str) and law in LAWS,
            f"law must be one of {LAWS}, got {law!r}; use 'textbook' (w = v*2y/L^2) or "
            "'seed' (w = 2y/L^2, the seed's node)")
    for name, value, unit in (("v", v, "m/s"), ("lookahead", lookahead, "m")):
        require(isinstance(value, (int, float, np.floating, np.integer)) and np.isfinite(value)
                and value > 0, f"{name} must be a positive finite number [{unit}], got {value!r}")


def law_gains(v, lookahead, law="textbook"):
    """Feedback gains ``(k_e [rad/(s·m)], k_psi [1/s])`` of ``w = −k_e·e − k_psi·psi``.

    Section 5.2 (figure 5.3) and 5.4 (figure 5.9) of the seed.

    Parameters
    ----------
    v : float
        Forward speed [m/s].
    lookahead : float
        Lookahead distance L [m].
    law : {"textbook", "seed"}
        ω = v·2y/L² (Coulter) or ω = 2y/L² (the seed's node).

    >>> [round(k, 9) for k in law_gains(0.2, 0.2, "seed")]
    [50.0, 10.0]
    """
    _check_model_inputs(v, lookahead, law)
    k_e = law_gain(float(v), float(lookahead), law)
    return k_e, k_e * lookahead


def _plant(v, tau):
    """Open-loop plant matrices (A, B, state names) from commanded w [rad/s] to the state."""
    if tau == 0.0:
        return np.array([[0.0, v], [0.0, 0.0]]), np.array([[0.0], [1.0]]), ["e", "psi"]
    a = np.array([[0.0, v, 0.0], [0.0, 0.0, 1.0], [0.0, 0.0, -1.0 / tau]])
    return a, np.array([[0.0], [0.0], [1.0 / tau]]), ["e", "psi", "w"]


def _zeta_wn(poles):
    """Damping ratio and natural frequency [rad/s] of the dominant mode of ``poles``.

    Two poles: from ``s² + 2·zeta·wn·s + wn²`` (so an overdamped pair gives zeta > 1).
    More poles: the least-damped complex pair if there is one, else the two slowest poles.
    """
    p = np.asarray(poles, dtype=complex)
    if len(p) > 2:
        complex_p = p[np.abs(p.imag) > 1e-9]
        if len(complex_p):
            q = complex_p[np.argmax(complex_p.real / np.abs(complex_p))]
            return float(-q.real / abs(q)), float(abs(q))
        p = p[np.argsort(np.abs(p))][:2]
    c1, c0 = float(-(p[0] + p[1]).real), float((p[0] * p[1]).real)
    wn = math.sqrt(c0) if c0 > 0 else float("nan")
    return c1 / (2.0 * wn), wn


@dataclass(frozen=True)
class LinearModel:
    """The lateral-error closed loop of pure pursuit on a straight line (python-control).

    Attributes
    ----------
    v, lookahead : float
        Linear speed [m/s] and lookahead L [m].
    law : str
        ``"textbook"`` or ``"seed"``.
    tau : float
        First-order actuator lag [s] (0: none).
    sys : control.StateSpace
        Closed loop; states ``e`` [m], ``psi`` [rad] (and ``w`` [rad/s] with a lag); input
        ``r``, the lateral position of the line [m]; outputs ``e``, ``psi``, ``w``.
    loop : control.TransferFunction
        Loop transfer function broken at the actuator input, ``K·(sI − A)⁻¹·B``.
    """

    v: float
    lookahead: float
    law: str
    tau: float
    sys: object = field(repr=False)
    loop: object = field(repr=False)

    @property
    def gains(self):
        """``(k_e, k_psi)``, see :func:`law_gains`."""
        return law_gains(self.v, self.lookahead, self.law)

    @property
    def poles(self) -> np.ndarray:
        """Closed-loop poles [rad/s], slowest first."""
        import control

        p = np.asarray(control.poles(self.sys), dtype=complex)
        return p[np.lexsort((p.imag, np.abs(p)))]

    @property
    def zeta(self) -> float:
        """Damping ratio of the dominant mode (from the poles of ``sys``)."""
        return _zeta_wn(self.poles)[0]

    @property
    def wn(self) -> float:
        """Natural frequency [rad/s] of the dominant mode (from the poles of ``sys``)."""
        return _zeta_wn(self.poles)[1]

    @property
    def stable(self) -> bool:
        """All closed-loop poles in the open left half-plane."""
        return bool(np.all(self.poles.real < 0))

    def response(self, offset=0.05, duration=None, n=4001) -> "ErrorResponse":
        """Response to an initial lateral offset [m] with the robot parallel to the line.

        ``duration`` [s] defaults to 10 time constants of the slowest pole.
        """
        import control

        require(np.isfinite(offset) and offset != 0, f"offset must be a non-zero number [m], got {offset!r}")
        if duration is None:
            duration = 10.0 / max(float(np.min(np.abs(self.poles.real))), 1e-6)
        t = np.linspace(0.0, float(duration), int(n))
        x0 = np.zeros(self.sys.nstates)
        x0[0] = offset
        r = control.initial_response(self.sys, t, x0)
        e, psi, w = np.asarray(r.outputs)
        return ErrorResponse(t=t, e=e, psi=psi, w=w, v=self.v, offset=float(offset),
                             label=f"linear {self.law}, L = {self.lookahead:g} m")

    def plot(self, ax=None):
        """The poles in the s-plane (:func:`ppbook.plots.analysis.plot_poles`)."""
        from .plots.analysis import plot_poles

        return plot_poles(self, ax=ax)


def _build_model(v, lookahead, law, tau):
    import control

    _check_model_inputs(v, lookahead, law)
    require(np.isfinite(tau) and tau >= 0, f"tau must be a non-negative lag [s], got {tau!r}")
    k_e, k_psi = law_gains(v, lookahead, law)
    a, b, states = _plant(float(v), float(tau))
    k = np.zeros((1, len(states)))
    k[0, :2] = k_e, k_psi
    c = np.eye(len(states)) if tau else np.vstack([np.eye(2), -k])
    d = np.zeros((3, 1)) if tau else np.array([[0.0], [0.0], [k_e]])
    sys = control.ss(a - b @ k, b * k_e, c, d, states=states, inputs=["r"],
                     outputs=["e", "psi", "w"], name=f"pp_{law}")
    loop = control.ss2tf(control.ss(a, b, k, 0.0))
    return LinearModel(v=float(v), lookahead=float(lookahead), law=law, tau=float(tau),
                       sys=sys, loop=loop)


def pure_pursuit_linear_model(v=_BURGER.max_speed, lookahead=0.2, law="textbook") -> LinearModel:
    """Linearise pure pursuit about a straight line (seed section 5.2, figure 5.3).

    Parameters
    ----------
    v : float
        Constant linear speed [m/s] (the seed's ``velocidad_normal``, 0.22).
    lookahead : float
        Lookahead distance L [m].
    law : {"textbook", "seed"}
        ``w = v·2y/L²`` or the seed's ``w = 2y/L²``.

    Returns
    -------
    LinearModel

    >>> m = pure_pursuit_linear_model(0.22, 0.2, "seed")
    >>> round(m.zeta, 3)
    1.508
    """
    return _build_model(v, lookahead, law, 0.0)


def with_actuator_lag(model: LinearModel, tau: float) -> LinearModel:
    """The same loop with a first-order lag ``tau·dw/dt = w_cmd − w`` [s] on the angular rate.

    The characteristic polynomial ``tau·s³ + s² + k_psi·s + k_e·v`` is stable iff
    ``tau < k_psi/(k_e·v) = L/v`` for both laws (Routh–Hurwitz).

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    tau : float
        First-order lag time constant on ω [s], >= 0.

    >>> m = pure_pursuit_linear_model(0.22, 0.2)
    >>> with_actuator_lag(m, 0.9 * 0.2 / 0.22).stable, with_actuator_lag(m, 1.1 * 0.2 / 0.22).stable
    (True, False)
    """
    require(np.isfinite(tau) and tau > 0, f"tau must be a positive lag [s], got {tau!r}")
    return _build_model(model.v, model.lookahead, model.law, tau)


def lag_stability_limit(model: LinearModel) -> float:
    """The largest stable first-order actuator lag, ``L/v`` [s] (Routh–Hurwitz, both laws).

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    """
    k_e, k_psi = model.gains
    return k_psi / (k_e * model.v)


@dataclass(frozen=True)
class Margins:
    """Stability margins of the loop transfer function (:func:`stability_margins`).

    ``gain_margin`` (factor, inf if the phase never crosses −180°), ``phase_margin`` [deg],
    ``crossover_frequency`` [rad/s] and ``delay_margin`` = phase margin / crossover [s].
    """

    gain_margin: float
    phase_margin: float
    crossover_frequency: float
    delay_margin: float
    model: LinearModel = field(repr=False)

    def frequency_response(self, omega=None):
        """``(omega [rad/s], |L(jw)|, phase [deg])`` of the loop, for a Bode plot."""
        import control

        if omega is None:
            wc = self.crossover_frequency if np.isfinite(self.crossover_frequency) else 1.0
            omega = np.logspace(np.log10(wc) - 2, np.log10(wc) + 2, 400)
        r = control.frequency_response(self.model.loop, omega)
        mag, phase = np.squeeze(r.magnitude), np.degrees(np.unwrap(np.squeeze(r.phase)))
        return np.asarray(omega), mag, phase

    def plot(self, ax=None):
        """Bode plot of the loop with the margins (:func:`ppbook.plots.analysis.plot_margins`)."""
        from .plots.analysis import plot_margins

        return plot_margins(self, ax=ax)


def stability_margins(model: LinearModel) -> Margins:
    """Gain, phase and delay margins of ``model.loop`` (``control.stability_margins``).

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).

    >>> round(stability_margins(pure_pursuit_linear_model(0.22, 0.14)).delay_margin, 3)
    0.331
    """
    import control

    gm, pm, _, _, wgc, _ = control.stability_margins(model.loop)
    wgc = float(wgc)
    delay = math.radians(float(pm)) / wgc if np.isfinite(wgc) and wgc > 0 else float("inf")
    return Margins(gain_margin=float(gm), phase_margin=float(pm), crossover_frequency=wgc,
                   delay_margin=delay, model=model)


def delay_margin(model: LinearModel) -> float:
    """The largest pure time delay [s] the continuous loop tolerates (phase margin / crossover).

    Textbook law: ``0.52·L/v``; seed law at L = 0.14 m, v = 0.22 m/s: about 0.10 s.

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    """
    return stability_margins(model).delay_margin


@dataclass(frozen=True)
class DiscreteModel:
    """The sampled-data loop: zero-order-hold plant, control computed every ``dt``.

    Attributes
    ----------
    model : LinearModel
        The continuous model it samples.
    dt : float
        Control period [s] (the seed's 20 Hz: 0.05).
    delay_steps : int
        Whole control periods between measuring the pose and applying the command.
    sys : control.StateSpace
        Discrete closed loop (outputs ``e``, ``psi``, ``w`` applied).
    """

    model: LinearModel
    dt: float
    delay_steps: int
    sys: object = field(repr=False)

    @property
    def poles(self) -> np.ndarray:
        """Closed-loop z-plane poles, slowest (largest |z|) first."""
        import control

        z = np.asarray(control.poles(self.sys), dtype=complex)
        return z[np.lexsort((z.imag, -np.abs(z)))]

    @property
    def c2d_poles(self) -> np.ndarray:
        """Poles of ``control.c2d(model.sys, dt)``: exactly ``exp(p·dt)`` of the continuous loop."""
        import control

        z = np.asarray(control.poles(control.c2d(self.model.sys, self.dt, method="zoh")), dtype=complex)
        return z[np.lexsort((z.imag, -np.abs(z)))]

    @property
    def equivalent_poles(self) -> np.ndarray:
        """``ln(z)/dt`` [rad/s] of the non-zero poles: the s-plane poles the sampling produces."""
        z = self.poles
        z = z[np.abs(z) > 1e-9]
        return np.log(z) / self.dt

    @property
    def zeta(self) -> float:
        """Damping ratio of the dominant equivalent mode."""
        return _zeta_wn(self.equivalent_poles)[0]

    @property
    def wn(self) -> float:
        """Natural frequency [rad/s] of the dominant equivalent mode."""
        return _zeta_wn(self.equivalent_poles)[1]

    @property
    def stable(self) -> bool:
        """All poles strictly inside the unit circle."""
        return bool(np.max(np.abs(self.poles)) < 1.0)

    def response(self, offset=0.05, duration=None) -> "ErrorResponse":
        """Sampled response to an initial lateral offset [m], robot parallel to the line."""
        import control

        if duration is None:
            duration = 10.0 / max(float(np.min(np.abs(self.model.poles.real))), 1e-6)
        n = int(round(duration / self.dt)) + 1
        t = np.arange(n) * self.dt
        x0 = np.zeros(self.sys.nstates)
        x0[0] = offset
        r = control.initial_response(self.sys, t, x0)
        e, psi, w = np.asarray(r.outputs)
        return ErrorResponse(t=t, e=e, psi=psi, w=w, v=self.model.v, offset=float(offset),
                             label=f"sampled {self.model.law}, dt = {self.dt:g} s")

    def plot(self, ax=None):
        """The z-plane poles against ``exp(p·dt)`` (:func:`ppbook.plots.analysis.plot_z_poles`)."""
        from .plots.analysis import plot_z_poles

        return plot_z_poles(self, ax=ax)


def discretise(model: LinearModel, dt=0.05, delay=0.0) -> DiscreteModel:
    """Sample the loop as the 20 Hz controller does (seed section 5.4, ``rospy.Rate(20)``).

    The plant is discretised with a zero-order hold (``control.c2d``); the pose is sampled,
    the command computed and held for ``dt``, optionally ``delay`` later (rounded to whole
    periods). Unlike ``c2d`` of the closed loop, whose poles are exactly ``exp(p·dt)``, this
    sampled-data loop moves its poles, the more the larger ``|p|·dt`` (the seed law's fast
    pole first), and the hold acts like a delay of about ``dt/2``.

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    dt : float
        Control period [s] (the seed's 20 Hz: 0.05).
    delay : float
        Command delay [s], rounded to whole ticks.

    >>> d = discretise(pure_pursuit_linear_model(0.22, 0.2), 0.05)
    >>> d.stable, d.zeta < 1 / 2**0.5
    (True, True)
    """
    import control

    require(np.isfinite(dt) and dt > 0, f"dt must be a positive control period [s], got {dt!r}")
    require(np.isfinite(delay) and delay >= 0, f"delay must be a non-negative time [s], got {delay!r}")
    n = int(round(delay / dt))
    require(abs(n * dt - delay) < 1e-9 * max(1.0, delay) + 1e-12,
            f"delay {delay!r} s is not a whole number of control periods dt = {dt!r} s; "
            "use a multiple of dt", ParameterError)
    a, b, _ = _plant(model.v, model.tau)
    plant = control.c2d(control.ss(a, b, np.eye(len(a)), 0.0), dt, method="zoh")
    phi, gam = np.asarray(plant.A), np.asarray(plant.B)
    nx = len(a)
    k = np.zeros((1, nx))
    k[0, :2] = model.gains
    k_e = model.gains[0]
    size = nx + n
    ad, bd = np.zeros((size, size)), np.zeros((size, 1))
    c, d = np.zeros((3, size)), np.zeros((3, 1))
    c[0, 0] = c[1, 1] = 1.0
    if n == 0:
        ad[:, :] = phi - gam @ k
        bd[:, :] = gam * k_e
        c[2, :], d[2, 0] = -k[0], k_e  # the command applied now
    else:
        ad[:nx, :nx] = phi
        ad[:nx, size - 1:] = gam  # the command computed n periods ago
        ad[nx, :nx] = -k[0]
        bd[nx, 0] = k_e
        for j in range(1, n):
            ad[nx + j, nx + j - 1] = 1.0
        c[2, size - 1] = 1.0
    if model.tau:
        c[2, :], d[2, 0] = 0.0, 0.0
        c[2, 2] = 1.0  # the lagged rate the wheels deliver
    sys = control.ss(ad, bd, c, d, dt, inputs=["r"], outputs=["e", "psi", "w"])
    return DiscreteModel(model=model, dt=float(dt), delay_steps=n, sys=sys)


def sampled_delay_margin(model: LinearModel, dt=0.05, max_steps=400) -> float:
    """The largest delay [s], in whole periods ``dt``, that keeps the sampled loop stable.

    NaN when even the undelayed sampled loop is unstable.

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).
    dt : float
        Control period [s] (the seed's 20 Hz: 0.05).
    max_steps : int
        Largest delay tried [ticks].
    """
    if not discretise(model, dt).stable:
        return float("nan")
    n = 0
    while n < max_steps and discretise(model, dt, (n + 1) * dt).stable:
        n += 1
    return n * dt


@dataclass(frozen=True, eq=False)
class ErrorResponse:
    """Lateral error after an initial offset, robot parallel to a straight line.

    Produced by the linear models and, in :mod:`ppbook.lessons.n05_pure_pursuit_derivation`, from a simulated run, so
    both are measured with the same definitions.

    Attributes
    ----------
    t : ndarray
        Time [s].
    e, psi, w : ndarray
        Lateral error [m], heading error [rad], angular rate [rad/s].
    v : float
        Speed [m/s] (distance travelled = v·t).
    offset : float
        Initial lateral offset e(0) [m].
    label : str
        Legend text.
    """

    t: np.ndarray
    e: np.ndarray
    psi: np.ndarray
    w: np.ndarray
    v: float
    offset: float
    label: str = ""

    @property
    def distance(self) -> np.ndarray:
        """Distance travelled along the line, ``v·t`` [m]."""
        return self.v * np.asarray(self.t)

    @property
    def undershoot(self) -> float:
        """How far e goes past zero, as a fraction of the offset: ``max(0, −min(e/e0))``.

        For a second-order loop this equals the step overshoot ``exp(−π·zeta/√(1 − zeta²))``
        (4.3 % for zeta = 1/√2), since ``1 − e/e0`` is a step response.
        """
        return float(max(0.0, -np.min(np.asarray(self.e) / self.offset)))

    @property
    def peak_time(self) -> float:
        """Time [s] of the largest excursion past zero (NaN when the undershoot is below 1e-6)."""
        ratio = np.asarray(self.e) / self.offset
        if self.undershoot <= 1e-6:
            return float("nan")
        return float(self.t[int(np.argmin(ratio))])

    @property
    def damped_frequency(self) -> float:
        """``π / peak_time`` [rad/s], the damped natural frequency of a second-order loop."""
        return math.pi / self.peak_time

    @property
    def settling_time(self) -> float:
        """First time [s] after which |e| stays within 2 % of the offset (NaN if never)."""
        outside = np.flatnonzero(np.abs(np.asarray(self.e)) > SETTLING_BAND * abs(self.offset))
        if len(outside) == 0:
            return float(self.t[0])
        if outside[-1] + 1 >= len(self.t):
            return float("nan")
        return float(self.t[outside[-1] + 1])

    @property
    def settling_distance(self) -> float:
        """Distance [m] travelled until |e| stays within 2 % of the offset."""
        return self.v * self.settling_time

    def features(self) -> dict:
        """Undershoot [-], peak time [s], damped frequency [rad/s], settling time [s], distance [m]."""
        return {"undershoot": self.undershoot, "peak_time": self.peak_time,
                "damped_frequency": self.damped_frequency, "settling_time": self.settling_time,
                "settling_distance": self.settling_distance}

    def plot(self, ax=None, **kwargs):
        """e/e0 against the distance travelled (:func:`ppbook.plots.analysis.plot_error_response`)."""
        from .plots.analysis import plot_error_response

        return plot_error_response(self, ax=ax, **kwargs)


def predicted_undershoot(model: LinearModel) -> float:
    """Undershoot of e past zero after an initial offset (ψ0 = 0), as a fraction of it.

    Computed from the python-control response of ``model.sys``; for the textbook law it is
    ``exp(−π) = 4.3 %``, for an overdamped loop (seed law at v < 0.5 m/s) zero.

    Parameters
    ----------
    model : LinearModel
        The closed loop (:func:`pure_pursuit_linear_model`).

    >>> round(predicted_undershoot(pure_pursuit_linear_model(0.22, 0.2)), 4)
    0.0432
    """
    return model.response(offset=1.0, n=20001).undershoot


@dataclass(frozen=True, eq=False)
class PoleMap:
    """Closed-loop poles over a sweep of lookaheads (a root locus in L).

    ``table``: one row per pole with columns law, lookahead [m], real, imag [rad/s], zeta, wn.
    """

    v: float
    table: object = field(repr=False)

    def plot(self, ax=None):
        """s-plane loci coloured by L (:func:`ppbook.plots.analysis.plot_pole_map`)."""
        from .plots.analysis import plot_pole_map

        return plot_pole_map(self, ax=ax)


def pole_map(v=_BURGER.max_speed, lookaheads=None, law=LAWS) -> PoleMap:
    """Closed-loop poles of both laws (or one) for each lookahead [m] at speed ``v`` [m/s].

    Textbook poles are ``(−1 ± j)·v/L`` (zeta constant); seed-law poles are
    ``(−1 ± √(1 − 2v))/L``.

    Parameters
    ----------
    v : float
        Forward speed [m/s].
    lookaheads : sequence of float, optional
        L values [m] (a default sweep when None).
    law : str, optional
        One law only (both when None).
    """
    import pandas as pd

    laws = (law,) if isinstance(law, str) else tuple(law)
    lookaheads = np.linspace(0.1, 1.0, 19) if lookaheads is None else np.atleast_1d(lookaheads)
    rows = []
    for name in laws:
        for lookahead in lookaheads:
            m = pure_pursuit_linear_model(v, float(lookahead), name)
            zeta, wn = m.zeta, m.wn
            rows += [{"law": name, "lookahead": float(lookahead), "real": p.real, "imag": p.imag,
                      "zeta": zeta, "wn": wn} for p in m.poles]
    return PoleMap(v=float(v), table=pd.DataFrame(rows))


def minimum_lookahead_for_saturation(v=_BURGER.max_speed, w_max=_BURGER.max_yaw_rate,
                                     law="textbook") -> float:
    """Smallest L [m] whose command never exceeds ``w_max`` [rad/s] (seed section 5.6).

    The target lies within L of the robot, so |y| ≤ L and |w| ≤ 2g/L with g = v (textbook)
    or 1 (seed law): L ≥ 2v/w_max (0.155 m on a Burger) or L ≥ 2/w_max (0.70 m).

    Parameters
    ----------
    v : float
        Forward speed [m/s].
    w_max : float
        Yaw-rate limit [rad/s] (Burger: 2.84).
    law : {"textbook", "seed"}
        ω = v·2y/L² (Coulter) or ω = 2y/L² (the seed's node).

    >>> round(minimum_lookahead_for_saturation(0.22, 2.84), 4)
    0.1549
    """
    _check_model_inputs(v, 1.0, law)
    require(np.isfinite(w_max) and w_max > 0, f"w_max must be a positive rate [rad/s], got {w_max!r}")
    return law_gain(float(v), 1.0, law) / w_max   # |w| <= gain·L: 2g/L <= w_max


@dataclass(frozen=True, eq=False)
class PursuitGeometry:
    """The pure pursuit arc of figure 5.3 (seed section 5.2), in the robot frame.

    ROS frame (REP 103): x forward, y left. The target at distance L has robot-frame
    coordinates ``(dx, dy) = L·(cos b, sin b)`` for bearing ``b``. The arc through the robot,
    tangent to its heading, has its centre on the y axis at ``(0, r)`` and passes through
    the target: ``dx² + (r − dy)² = r²``, so ``r = L²/(2·dy)`` and ``κ = 1/r = 2·dy/L²``.
    The seed draws the lateral axis as x, so it writes ``r = L²/(2Δx)`` with its Δx = our dy.

    Attributes
    ----------
    bearing : float
        Bearing of the target from the heading [rad], in (−π, π).
    lookahead : float
        Chord length L [m].
    target : ndarray (2,)
        (dx, dy) [m] in the robot frame.
    curvature : float
        κ = 2·dy/L² [1/m] (signed: positive turns left).
    """

    bearing: float
    lookahead: float
    target: np.ndarray
    curvature: float

    @property
    def radius(self) -> float:
        """Signed turning radius r = L²/(2·dy) [m] (inf for a target dead ahead)."""
        return math.inf if self.curvature == 0 else 1.0 / self.curvature

    @property
    def centre(self) -> np.ndarray:
        """Centre of curvature (0, r) [m] in the robot frame (None-like inf for a straight line)."""
        return np.array([0.0, self.radius])

    @property
    def d(self) -> float:
        """The seed's d = r − Δ(lateral) [m]: from the target's lateral coordinate to the centre."""
        return self.radius - float(self.target[1])

    def arc(self, n=100) -> np.ndarray:
        """Points (n, 2) [m] of the arc from the robot to the target, robot frame."""
        if self.curvature == 0:
            return np.linspace([0.0, 0.0], self.target, n)
        r = self.radius
        sweep = 2.0 * self.bearing  # the arc's heading change is twice the bearing
        a = np.linspace(0.0, sweep, n)
        return np.stack([r * np.sin(a), r * (1.0 - np.cos(a))], axis=1)

    def plot(self, ax=None):
        """Figure 5.3 (:func:`ppbook.plots.analysis.plot_pursuit_geometry`)."""
        from .plots.analysis import plot_pursuit_geometry

        return plot_pursuit_geometry(self, ax=ax)


def pursuit_geometry(bearing=0.6, lookahead=0.2) -> PursuitGeometry:
    """The arc pure pursuit commands towards a target at ``bearing`` [rad] and distance L [m].

    Seed section 5.2, figure 5.3: ``1/r = 2·Δ/L²`` with Δ the target's lateral offset.

    Parameters
    ----------
    bearing : float
        Bearing of the target from the heading [rad], |bearing| < π.
    lookahead : float
        Lookahead distance L [m].

    >>> g = pursuit_geometry(math.pi / 2, 0.2)   # target straight to the left: a semicircle
    >>> round(g.radius, 6), round(g.curvature, 6)
    (0.1, 10.0)
    """
    require(np.isfinite(bearing) and abs(bearing) < math.pi,
            f"bearing must be a finite angle in (-pi, pi) [rad], got {bearing!r}")
    _check_model_inputs(1.0, lookahead, "textbook")
    target = lookahead * np.array([math.cos(bearing), math.sin(bearing)])
    return PursuitGeometry(bearing=float(bearing), lookahead=float(lookahead), target=target,
                           curvature=pursuit_curvature(float(target[1]), float(lookahead)))
