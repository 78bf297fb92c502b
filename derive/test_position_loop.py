"""Position loop: Eq. (24) in its atan2 form, the reference attitude rates, the acceleration estimate."""
import numpy as np
import sympy as sp

from tririse.derive import position_loop as pl
from tririse.derive import symbols as sym


def test_thrust_and_attitude_invert_the_virtual_control():
    assert pl.check_thrust_and_attitude_invert_virtual_control()
    assert pl.check_phi_d_equals_printed_asin()


def test_reference_rates_are_the_time_derivative_of_eq24():
    """Along v(t), psi_d(t) polynomials, the derived eta_d_dot equals central differences of (24), the
    extensions off (derive/test_envelope.py has them on)."""
    T, phi_d, theta_d = pl.thrust_and_attitude()
    args = (*sym.v_ctrl, sym.psi_d, sym.g, sym.m)
    angles = sp.lambdify(args, [phi_d, theta_d])
    rates = sp.lambdify((*args, *sym.v_ctrl_dot, sym.psi_d_dot), list(pl.reference_attitude_rates()))
    rng = np.random.default_rng(3)
    for _ in range(50):
        c = rng.uniform(-3, 3, (4, 3))  # v(t) = c0 + c1 t + c2 t^2, psi_d(t) = c3 . (1, t, t^2)
        v = lambda t, c=c: c[0] + c[1] * t + c[2] * t * t  # noqa: E731
        psi = lambda t, c=c: c[3] @ [1, t, t * t]  # noqa: E731
        t0, h = rng.uniform(-1, 1), 1e-5
        fd = (np.array(angles(*v(t0 + h), psi(t0 + h), 9.81, 0.5))
              - np.array(angles(*v(t0 - h), psi(t0 - h), 9.81, 0.5))) / (2 * h)
        exact = rates(*v(t0), psi(t0), 9.81, 0.5, *(c[1] + 2 * c[2] * t0), c[3][1] + 2 * c[3][2] * t0)
        assert np.allclose(exact[:2], fd, rtol=1e-6, atol=1e-7)
        assert exact[2] == c[3][1] + 2 * c[3][2] * t0


def test_acceleration_estimate_vanishes_at_a_tilted_hover_only_with_the_side_force():
    """Hover with roll phi balancing the side force b3: (0, -b3, T) rotated is m g e3.  The estimate
    without b3 would report b3/m of sideways acceleration, the bias docs/scenarios.md describes."""
    b3, T, phi = sp.symbols("b3 T phi0", positive=True)
    at = {sym.phi: -phi, sym.theta: 0, sym.psi: 0, sym.side_force: b3, sym.T: T}  # roll left against b3
    est = pl.paper(pl.acceleration_estimate()).subs(at)
    # R_x(phi)(0, -b3, T) = (0, 0, m g) at roll -phi0
    balance = {b3: sym.m * sym.g * sp.sin(phi), T: sym.m * sym.g * sp.cos(phi)}
    assert sp.simplify(est.subs(balance)) == sp.zeros(3, 1)
    without = est.subs(b3, 0).subs(balance)
    assert sp.simplify(without.dot(without) - (sym.g * sp.sin(phi)) ** 2) == 0  # |bias| = b3 / m


def test_outer_loop_is_pd_on_position_with_acceleration_feedforward():
    """As printed (observer off) on the measurement; with the observer on, on its estimates (p, z) from the
    second step and on the measurement at the first (where the estimates start at it)."""
    for observer_on, start, position, velocity in ((0, 0, sym.xi, sym.xi_dot), (1, 0, sym.p_est, sym.z_obs),
                                                   (1, 1, sym.xi, sym.xi_dot)):
        v = pl.outer_loop().subs({sym.observer_bandwidth: observer_on, sym.observer_start: start})
        assert v.jacobian(position) == -sym.K_xi[:, 0:3] and v.jacobian(velocity) == -sym.K_xi[:, 3:6]
        assert v.jacobian(sym.xi_d_ddot) == sp.eye(3)
