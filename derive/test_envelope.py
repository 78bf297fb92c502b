"""The thrust and tilt envelope: what it guarantees, that its rates are the time derivative of the
attitude it commands, and that switched off it is the paper's Eq. (24)."""
import math

import numpy as np
import sympy as sp

from tririse.derive import envelope
from tririse.derive import position_loop as pl
from tririse.derive import symbols as sym

M, G, F_MAX, TILT, RANGE = 0.5, 9.81, 4.0, math.radians(40.0), (0.1, 0.9)
LIMITS = [float(x) for x in envelope.limits().subs({sym.m: M, sym.f_max: F_MAX, sym.tilt_max: TILT,
                                                    sym.thrust_range[0]: RANGE[0], sym.thrust_range[1]: RANGE[1]})]
ARGS = (*sym.v_ctrl, sym.psi_d, sym.g, sym.m, sym.envelope_on, *sym.envelope_limits, sym.side_force_on,
        sym.side_force, sym.observer_bandwidth, sym.side_est, *sym.v_ctrl_dot, sym.psi_d_dot)
#: The observer's bandwidth [rad/s] when the side force inverted moves (the observer's b-bar, derive.observer).
OMEGA = 4.0
#: tan(tilt_max - gamma_b) of the side force's reserve, at c_e
_BUDGET = sp.lambdify((envelope.PROJECTED[2], sym.envelope_limits[2], sym.side_force_on, envelope.SIDE_FORCE[0], sym.m),
                      envelope.reserved_tan(envelope.PROJECTED[2]).subs(envelope.SIDE_LIMIT[0],
                                                                        envelope.side_sine_limit()))
_STAGED = pl.staged_attitude()
_ATTITUDE = pl.staged_function(ARGS, [_STAGED.T, _STAGED.phi_d, _STAGED.theta_d, *_STAGED.eta_d_dot])


def _attitude(on, b3=0.0, side=1, b3_rate=None):
    """(T, phi_d, theta_d) and, with the rates (v_dot, psi_d_dot) given, eta_d_dot, of the demand v, psi_d with the
    envelope ``on`` and the side force b3 [N] (inverted when ``side``): the previous command's, held (the observer
    off), or with ``b3_rate`` [N/s] the observer's b-bar = b3, moving at that rate (b3_prev = b3 + b3_rate / OMEGA)."""
    held = b3_rate is None
    observer = (0.0, 0.0, b3) if held else (OMEGA, b3, b3 + b3_rate / OMEGA)

    def f(v, psi, v_dot=(0.0, 0.0, 0.0), psi_dot=0.0):
        w, b_bar, b_prev = observer
        out = _ATTITUDE(*v, psi, G, M, on, *LIMITS, side, b_prev, w, b_bar, *v_dot, psi_dot)
        return out[:3], out[3:]
    return f


def test_every_demand_is_flown_within_tilt_and_thrust():
    """Random demands up to 10 g, any direction, including v_z + g <= 0, and side forces up to 10 times the
    weight: the commanded attitude is finite, its thrust axis tilts at most tilt_max, and thrust lies in
    [T_min, T_max]."""
    rng = np.random.default_rng(1)
    for _ in range(2000):
        v, psi = rng.normal(0, 30, 3) * rng.choice([0.01, 0.3, 1, 3]), rng.uniform(-math.pi, math.pi)
        b3 = rng.normal(0, 1) * rng.choice([0.0, 0.3, 3.0, 50.0])
        (T, phi_d, theta_d), _ = _attitude(1, b3)(v, psi)
        tilt = math.acos(min(1.0, math.cos(phi_d) * math.cos(theta_d)))
        assert tilt <= TILT + 1e-12, (v, psi, b3)
        assert 3 * F_MAX * RANGE[0] * math.sqrt(0.75) * (1 - 1e-12) <= T <= 3 * F_MAX * RANGE[1] * (1 + 1e-12)


def test_a_descent_faster_than_free_fall_flies_level_at_the_lowest_thrust():
    (T, phi_d, theta_d), _ = _attitude(1)((0.0, 0.0, -30.0), 0.3)
    assert (phi_d, theta_d) == (0.0, 0.0) and math.isclose(T, 3 * F_MAX * RANGE[0])


def test_a_small_tilt_max_bounds_the_side_force_angle_too():
    """tilt_max 10 deg below the side force's 30 deg clamp: a side force of 3 times the weight, hovering, rolls the
    thrust axis by tilt_max exactly, not more."""
    limits = [float(x) for x in envelope.limits().subs({sym.m: M, sym.f_max: F_MAX, sym.tilt_max: math.radians(10),
                                                        sym.thrust_range[0]: RANGE[0], sym.thrust_range[1]: RANGE[1]})]
    T, phi_d, theta_d = _ATTITUDE(0, 0, 0, 0.0, G, M, 1, *limits, 1, 3 * M * G, 0.0, 0.0, 0, 0, 0, 0)[:3]
    assert math.isclose(abs(phi_d), math.radians(10), rel_tol=1e-12) and theta_d == 0


def test_rates_are_the_time_derivative_of_the_commanded_attitude():
    """Along random v(t), psi_d(t) in every region of the projection (inside, vertical clamp low or high,
    tilt-limited), with the side force inverted, held or moving (the observer's b-bar(t)), the derived eta_d_dot
    equals central differences of the projected (24)."""
    rng = np.random.default_rng(4)
    regions = {"inside": 0, "low": 0, "high": 0, "tilted": 0}
    for _ in range(400):
        c = rng.normal(0, 1, (4, 3)) * [[8, 8, 15], [3, 3, 3], [1, 1, 1], [1, 1, 1]]
        v = lambda t, c=c: c[0] + c[1] * t + c[2] * t * t  # noqa: E731
        psi = lambda t, c=c: c[3] @ [1, t, t * t]  # noqa: E731
        t0, h = rng.uniform(-1, 1), 1e-6
        vz = v(t0)[2] + G
        n = math.hypot(*v(t0)[:2])
        vert = min(max(vz, LIMITS[0]), LIMITS[1])
        b3, b3_rate = float(rng.choice([0.0, 0.4, -0.4])), float(rng.choice([0.0, 0.5, -2.0]))
        b3_at = lambda t, b3=b3, b3_rate=b3_rate: b3 + b3_rate * t  # noqa: E731
        allowed = vert * _BUDGET(vert, LIMITS[2], 1, b3_at(t0), M)
        margins = [abs(vz - LIMITS[0]), abs(vz - LIMITS[1]), abs(n - allowed)]
        if min(margins) < 1e-3:
            continue  # on a switching surface, where the projection has no derivative
        regions["low" if vz < LIMITS[0] else "high" if vz > LIMITS[1] else
                "tilted" if n > allowed else "inside"] += 1
        def f(t, rates=None, v=v, psi=psi, b3_at=b3_at, b3_rate=b3_rate):
            g = _attitude(1, b3_at(t), b3_rate=b3_rate if b3_rate != 0.0 else None)
            return g(v(t), psi(t)) if rates is None else g(v(t), psi(t), *rates)
        fd = (np.array(f(t0 + h)[0][1:]) - np.array(f(t0 - h)[0][1:])) / (2 * h)
        _, exact = f(t0, (c[1] + 2 * c[2] * t0, c[3][1] + 2 * c[3][2] * t0))
        assert np.allclose(exact[:2], fd, rtol=1e-5, atol=1e-6), (regions, exact, fd)
    assert min(regions.values()) >= 20, regions


def test_switched_off_it_is_the_paper_eq24():
    """With the envelope gain 0 every piece selects its argument: (24) and its rates as printed."""
    a, b, c = pl._attitude_components()
    T, phi_d, theta_d = pl.thrust_and_attitude()
    assert sp.simplify(T - sym.m * sp.sqrt(a**2 + b**2 + c**2)) == 0
    assert sp.simplify(phi_d - sp.atan(a / sp.sqrt(b**2 + c**2))) == 0
    assert sp.simplify(theta_d - sp.atan(b / c)) == 0
    assert not any(x.has(sp.Piecewise) for x in (T, phi_d, theta_d, *pl.reference_attitude_rates()))
