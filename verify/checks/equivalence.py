"""Generated C against the numpy reference on random inputs.

Sampling (per function, N draws): roll and pitch uniform in +-80 deg, yaw in +-180 deg, rates
(eta_dot, Omega) in +-5 rad/s, thrusts in [0, 5] N, delta in +-45 deg, position in +-10 m,
velocity in +-5 m/s, tau_d in +-0.5 N m, and every parameter uniform within +-50 % of the
file's (alpha capped at 89 deg so that it stays a valid geometry) but f_min, which is r f_max with r
uniform in [0, 0.5] (0 in a quarter of the vehicles) whatever the file's, drawn again until the vehicle is
one tri_controller_init accepts (airframes.tricopter.tables.params_valid: J within the triangle inequality, the rule on
f_min).  A positive f_min leaves the tail's thrusts an annulus, not a disc: at the least pitch torque the
tail thrust is f_min, not 0, and its direction counts (a file with f_min = 0 would never test that).
tri_allocation_constants (static in tricopter.c): the constants tri_controller_init stores in tri_controller.alloc,
against the oracle's (verify/oracle/saturation.py allocation_constants), by the names of
airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS; every one is well conditioned (no sum cancels: det and yaw1 add
positive terms), so the error is the rounding, within TOLERANCE, and in a float build (``float_constants_error``)
within FLOAT_CONSTANTS_TOLERANCE of the oracle on the float-rounded parameters.
tri_controller_step: three steps of a fresh controller (any law at random) with random gains, references and
measurements (Sampler.gains, .reference, .measurement) and dt in [0.1, 10] ms; every command field compared, and
the status and saturation bits must be equal.  The actuator limits are sampled with the other
parameters, so most controller samples saturate (the positions lie up to 20 m from the reference).
Error metric per sample: max over outputs of |c - ref| / (1 + |ref|) (ERROR_METRIC).  For the
forward evaluations that error is itself the rounding error and must stay <= TOLERANCE.  Two
functions are ill conditioned somewhere in the sampled domain, and there both implementations
amplify their rounding alike, so the error is divided by the sample's condition number:
- tri_coriolis: each entry of C = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi is a sum of terms of size
  J |eta_dot| that may cancel, so its rounding is eps times the sum of the terms' magnitudes m_ij (C
  evaluated on |Psi|, |J|, |Psi_dot|, |eta_dot|), not eps |C_ij|, and in any unit of J: the error is
  |c - ref| / m, the componentwise condition number being m_ij / (1 + |C_ij|) (``coriolis_error``).  With
  J = 1e12 kg m^2 an entry that cancels to 1e-8 of its terms had a raw error of 1e-8 and has a scaled one
  of 5e-16; with J = 1e-15 a wrong coefficient, which the raw error (2e-22 against 1 + |ref|) hid, fails
  (verify/checks/test_scale_aware.py).
- tri_wrench_inverse: delta = atan2(f3 sin delta, f3 cos delta) moves by |dw| / f3, so
  kappa = ||w||_inf (1 + 1/f3); tolerance INVERSE_TOLERANCE.  With tail thrusts of 1e-7 .. 1e-4 N the
  raw error exceeds 1e-12 and the scaled one stays below 1e-15 (verify/checks/test_equivalence.py).
- tri_controller_step: (24) and its derivative eta_d_dot are singular at a demanded roll or pitch
  of 90 deg (the random references lie up to 20 m away), with kappa = 1 / (cos phi_d cos theta_d)^2,
  the largest over the steps so far; tolerance TOLERANCE.  The sample of ill_conditioned_step.json
  (phi_d = 89.8 deg) has a raw error of 2.0e-12 and a scaled one of 8e-17.
No scaling hides a wrong coefficient: a relative error of 1e-7 in one term still fails
(verify/checks/test_equivalence.py).
"""
from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from tririse.airframes.tricopter.tables import (
    ALLOCATION_CONSTANT_FIELDS,
    COMMAND_FIELDS,
    GAIN_BOUNDS,
    GAIN_FIELDS,
    LAW,
    PARAM_FIELDS,
    params_valid,
)
from tririse.airframes.tricopter.vehicle import Vehicle
from tririse.core.layout import by_field, layout_slices
from tririse.toolchain.library import Library, TriGains, from_struct, params_struct, to_struct
from tririse.verify.oracle import model as oracle
from tririse.verify.oracle.controller import Controller
from tririse.verify.oracle.saturation import allocation_constants

TOLERANCE = 1e-12
INVERSE_TOLERANCE = 1e-14
#: The float build's allocation constants against the oracle's on the same (float-rounded) parameters: 8 float
#: epsilons (1.2e-7), a few roundings of float arithmetic.
FLOAT_CONSTANTS_TOLERANCE = 8 * float(np.finfo(np.float32).eps)
ERROR_METRIC = ("max |c - ref| / (1 + |ref|) over the outputs, divided by the sample's condition number for "
                "tri_coriolis (sum of the terms' magnitudes / (1 + |ref|), per entry), "
                "tri_wrench_inverse (||w||_inf (1 + 1/f3)) and tri_controller_step (1 / (cos phi_d cos theta_d)^2)")
DEG = np.pi / 180.0
_AT = {name: sl.start for name, sl in layout_slices(PARAM_FIELDS).items()}
#: The largest f_min / f_max drawn (tri_controller_init's rule on f_min refuses much above it).
F_MIN_FRACTION = 0.5


@dataclass(frozen=True)
class Result:
    function: str
    samples: int
    worst_error: float
    worst_index: int
    tolerance: float

    @property
    def ok(self) -> bool:
        return self.worst_error <= self.tolerance


def relative_error(c, r) -> float:
    c, r = np.ravel(c), np.ravel(r)
    return float(np.max(np.abs(c - r) / (1.0 + np.abs(r))))


class Sampler:
    def __init__(self, vehicle: Vehicle, seed: int):
        self.rng = np.random.default_rng(seed)
        self.center = np.array(vehicle.vector())

    def params(self):
        """Each parameter within +-50 % of the file's, alpha capped at 89 deg, f_min = r f_max with r
        uniform in [0, F_MIN_FRACTION] (0 in a quarter of the draws); drawn again until the vehicle is one
        tri_controller_init accepts (J within the triangle inequality, the rule on f_min)."""
        while True:
            p = self.center * self.rng.uniform(0.5, 1.5, self.center.size)
            p[_AT["alpha"]] = min(p[_AT["alpha"]], 89 * DEG)
            r = 0.0 if self.rng.random() < 0.25 else self.rng.uniform(0.0, F_MIN_FRACTION)
            p[_AT["f_min"]] = r * p[_AT["f_max"]]
            if params_valid(p):
                return p

    def eta(self):
        return np.array([*self.rng.uniform(-80 * DEG, 80 * DEG, 2), self.rng.uniform(-np.pi, np.pi)])

    def rates(self):
        return self.rng.uniform(-5, 5, 3)

    def thrusts(self):
        return self.rng.uniform(0, 5, 3)

    def delta(self):
        return float(self.rng.uniform(-45 * DEG, 45 * DEG))

    def state(self):
        return np.concatenate([self.rng.uniform(-10, 10, 3), self.rng.uniform(-5, 5, 3),
                               self.eta(), self.rates()])

    def tau_d(self):
        return self.rng.uniform(-0.5, 0.5, 3)

    def wrench_vector(self):
        """A body force [N] or torque [N m] component vector, uniform in +-5."""
        return self.rng.uniform(-5, 5, 3)

    def gains(self):
        """K_xi = [diag(kp) diag(kd)] + small couplings; alpha_eta, beta_eta in [1, 10], k_s in [1, 40],
        h_eta in [0, 30]; the envelope on or off, tilt_max in [10, 80] deg, T_min in [0.02, 0.3], T_max in
        [0.5, 1] (drawn again until T_min < T_max cos(tilt_max)), the observer off or in [0.5, 10] rad/s, each
        measurement filter off or in [0.5, 100] Hz, the motor lead off or tau_m in [5, 80] ms with tau_f in
        [2, 20] ms, the servo-aware allocation off or servo_lag in [5, 80] ms, the side force inverted or not."""
        K = np.hstack([np.diag(self.rng.uniform(0.5, 10, 3)), np.diag(self.rng.uniform(0.5, 10, 3))])
        K += self.rng.uniform(-0.3, 0.3, K.shape)
        while True:
            tilt, thrust = self.rng.uniform(10 * DEG, 80 * DEG), self.rng.uniform([0.02, 0.5], [0.3, 1.0])
            if thrust[0] < thrust[1] * math.cos(tilt):
                break
        observer = 0.0 if self.rng.random() < 0.25 else self.rng.uniform(0.5, 10)
        filters = np.where(self.rng.random(4) < 0.25, 0.0, self.rng.uniform(0.5, 100, 4))
        lead = [0.0 if self.rng.random() < 0.25 else self.rng.uniform(0.005, 0.08), self.rng.uniform(0.002, 0.02)]
        servo_lag = 0.0 if self.rng.random() < 0.5 else self.rng.uniform(0.005, 0.08)
        alpha_beta = self.rng.uniform(1, 10, 6)
        drawn = {"K_xi": K.ravel(), "alpha_eta": alpha_beta[:3], "beta_eta": alpha_beta[3:],
                 "k_s": self.rng.uniform(1, 40, 3), "h_eta": self.rng.uniform(0, 30, 3),
                 "envelope": float(self.rng.integers(0, 2)), "tilt_max": tilt, "thrust_range": thrust,
                 "observer": observer, "filter_hz": filters, "motor_lead": lead, "servo_lag": servo_lag,
                 "tail_side_force": float(self.rng.integers(0, 2))}
        # a gain with no rule here but bounds in the tables is drawn uniformly within them (a new gain needs no
        # edit here); one with neither stops the sampler, naming it
        bounded = [name for name in GAIN_BOUNDS if name not in drawn]
        return np.array(by_field(GAIN_FIELDS, drawn, "the equivalence sampler's gains", unused=bounded,
                                 fill=lambda f, i: self.rng.uniform(*GAIN_BOUNDS[f.name])), dtype=float)

    def reference(self):
        """xi_d in +-10 m, its derivatives in +-2, psi_d in +-pi, psi_d_dot in +-1 rad/s."""
        return np.concatenate([self.rng.uniform(-10, 10, 3), self.rng.uniform(-2, 2, 9),
                               [self.rng.uniform(-np.pi, np.pi), self.rng.uniform(-1, 1)]])

    def measurement(self):
        """Near-hover flight: roll and pitch in +-40 deg, position within 1 m of the reference."""
        return np.concatenate([self.rng.uniform(-10, 10, 3), self.rng.uniform(-2, 2, 3),
                               [*self.rng.uniform(-40 * DEG, 40 * DEG, 2), self.rng.uniform(-np.pi, np.pi)],
                               self.rng.uniform(-2, 2, 3)])


def inverse_error(lib: Library, p, f, delta) -> tuple[float, float]:
    """tri_wrench_inverse of the wrench of (f, delta) against the oracle's: the raw error and the
    error divided by the condition number ||w||_inf (1 + 1/f3)."""
    w = oracle.wrench(p, f, delta)
    c_f, c_delta = lib.wrench_inverse(params_struct(p), w)
    r_f, r_delta = oracle.wrench_inverse(p, w)
    raw = max(relative_error(c_f, r_f), relative_error(c_delta, r_delta))
    return raw, raw / (float(np.max(np.abs(w))) * (1.0 + 1.0 / r_f[2]))


def coriolis_magnitude(p, eta, eta_dot) -> np.ndarray:
    """The sum of the magnitudes of the terms of each entry of C(eta, eta_dot) (3, 3): C evaluated on the
    absolute values of its factors, so that |C| <= it and C's rounding is a few eps times it."""
    J = np.abs(oracle.unpack(p)[2])
    phi, theta, _ = eta
    P, Rxt, Ryt = np.abs(oracle.psi_matrix(eta)), np.abs(oracle.rot_x(phi).T), np.abs(oracle.rot_y(theta).T)
    dRxt, dRyt = np.abs(oracle.skew(oracle.E1)) @ Rxt, np.abs(oracle.skew(oracle.E2)) @ Ryt
    rates = np.abs(eta_dot)
    Pd = np.column_stack([np.zeros(3), rates[0] * dRxt @ oracle.E2,
                          rates[0] * dRxt @ Ryt @ oracle.E3 + rates[1] * Rxt @ dRyt @ oracle.E3])
    return P.T @ J @ Pd + P.T @ np.abs(oracle.skew(P @ rates)) @ J @ P


def coriolis_error(lib: Library, p, eta, eta_dot) -> tuple[float, float]:
    """tri_coriolis against the oracle's: the raw error and the error relative to the terms' magnitudes,
    max |c - ref| / m with m = coriolis_magnitude (an entry with no terms, m = 0, must be exact)."""
    c, r = np.ravel(lib.coriolis(params_struct(p), eta, eta_dot)), np.ravel(oracle.coriolis(p, eta, eta_dot))
    error, m = np.abs(c - r), np.ravel(coriolis_magnitude(p, eta, eta_dot))
    scaled = np.where(m > 0, error / np.where(m > 0, m, 1.0), np.where(error > 0, np.inf, 0.0))
    return relative_error(c, r), float(np.max(scaled))


def controller_error(lib: Library, p, gains, law: int, steps) -> tuple[float, float]:
    """A fresh controller, C and oracle, through ``steps`` [(y, r, dt)]: the raw error over every
    command field, and the error divided by the condition number 1 / (cos phi_d cos theta_d)^2 (the
    largest so far); inf if a status or saturation bit differs."""
    status, c = lib.controller_init(params_struct(p), to_struct(TriGains, gains), law)
    if status != 0:
        raise RuntimeError(f"tri_controller_init returned {status}")
    py = Controller(p, gains, law)
    raw, scaled, kappa = 0.0, 0.0, 1.0
    for y, r, dt in steps:
        cmd = lib.controller_step(c, y, r, dt)
        got, want = from_struct(cmd), py.step(y, r, dt)
        if (cmd.status, cmd.saturation) != (want["status"], want["saturation"]):
            return math.inf, math.inf  # a different status or saturation is a disagreement of any size
        phi_d, theta_d = want["eta_d"][0], want["eta_d"][1]
        kappa = max(kappa, 1.0 / (math.cos(phi_d) * math.cos(theta_d)) ** 2)
        e = max(relative_error(got[f.name], want[f.name]) for f in COMMAND_FIELDS)
        raw, scaled = max(raw, e), max(scaled, e / kappa)
    return raw, scaled


def constants_error(alloc, p) -> float:
    """tri_controller.alloc (``alloc``, as tri_controller_init set it up for the parameters p) against the
    oracle's allocation constants of p."""
    want = by_field(ALLOCATION_CONSTANT_FIELDS, allocation_constants(p), "the oracle's allocation constants")
    return relative_error(np.array(alloc[:], float), want)


def float_constants_error(init, p, gains) -> float:
    """``constants_error`` of a float build (``init``: toolchain.library.FloatControllerInit) against the oracle
    on the parameters as the float build holds them, rounded to float."""
    status, c = init(p, gains, LAW["LAW_RISE"])
    if status != 0:
        raise RuntimeError(f"tri_controller_init (float) returned {status}")
    return constants_error(c.alloc, np.asarray(p, np.float32).astype(float))


def _cases(lib: Library, s: Sampler) -> dict[str, Callable[[], float]]:
    def one(c_fn, r_fn, *draws):
        def run():
            p = s.params()
            args = [d() for d in draws]
            return relative_error(c_fn(params_struct(p), *args), r_fn(p, *args))
        return run

    def inverse():
        return inverse_error(lib, s.params(), s.thrusts(), s.delta())[1]

    def coriolis():
        return coriolis_error(lib, s.params(), s.eta(), s.rates())[1]

    def controller():
        """Three steps of a fresh controller: the first sets the RISE and observer states, the second uses
        them and side_force, the third the disturbance estimate the second made."""
        p, gains, law = s.params(), s.gains(), int(s.rng.integers(0, len(LAW)))
        steps = [(s.measurement(), s.reference(), float(s.rng.uniform(1e-4, 1e-2))) for _ in range(3)]
        return controller_error(lib, p, gains, law, steps)[1]

    def constants():
        """tri_allocation_constants, which tri_controller_init calls (it is not exported)."""
        p = s.params()
        status, c = lib.controller_init(params_struct(p), lib.gains_default(), LAW["LAW_RISE"])
        if status != 0:
            raise RuntimeError(f"tri_controller_init returned {status}")
        return constants_error(c.alloc, p)

    return {
        "tri_rotation": one(lib.rotation, lambda p, e: oracle.rotation(e), s.eta),
        "tri_mass_matrix": one(lib.mass_matrix, oracle.mass_matrix, s.eta),
        "tri_coriolis": coriolis,
        "tri_wrench": one(lib.wrench, oracle.wrench, s.thrusts, s.delta),
        "tri_wrench_inverse": inverse,
        "tri_dynamics": one(lib.dynamics, oracle.dynamics, s.state, s.thrusts, s.delta, s.tau_d),
        "tri_rotor_forces": one(lib.rotor_forces, lambda p, f, d: np.concatenate(oracle.force_torque(p, f, d)),
                                s.thrusts, s.delta),
        "tri_rigid_body": one(lib.rigid_body, oracle.rigid_body, s.state, s.wrench_vector, s.wrench_vector),
        "tri_controller_step": controller,
        # last, so that the draws of the cases before it are the same as without it
        "tri_allocation_constants": constants,
    }


def run(lib: Library, vehicle: Vehicle, n: int = 10_000, seed: int = 0,
        progress: Callable[[str, int, int], None] | None = None) -> list[Result]:
    """Worst error of every generated function over ``n`` random samples each."""
    results = []
    cases = _cases(lib, Sampler(vehicle, seed))
    for i, (name, case) in enumerate(cases.items()):
        errors = np.empty(n)
        for j in range(n):
            errors[j] = case()
        if progress:
            progress(name, i + 1, len(cases))
        worst = int(np.argmax(errors))
        tolerance = INVERSE_TOLERANCE if name == "tri_wrench_inverse" else TOLERANCE
        results.append(Result(name, n, float(errors[worst]), worst, tolerance))
    return results
