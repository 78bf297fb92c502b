"""The observer: its error dynamics, and that its discrete form converges to a constant unmodelled acceleration
and to the true position from any start."""
import numpy as np
import sympy as sp

from tririse.derive import observer
from tririse.derive import symbols as sym
from tririse.derive.rotations import R_inertial_body


def test_error_dynamics_are_a_triple_pole_at_minus_omega_and_a_damped_pair_in_position():
    assert observer.check_error_dynamics()


def test_discrete_observer_finds_a_constant_disturbance():
    """xi_ddot = a + d with the previous command's a and d constant: the forward-Euler update of the
    generated form brings d_hat to d (to 1e-9 after 20 s at 1 kHz, omega_o = 2 rad/s), and p to xi within the forward
    Euler's lag dt |xi_ddot| / (2 omega_o) under a constant acceleration (0.3 mm here; nothing at hover)."""
    z_next, d_next, est_next = observer.observer_update()
    est = [*sym.p_est, *sym.eps_v, *sym.eps_p, sym.side_est]
    args = (*sym.xi, *sym.xi_dot, *sym.eta, *sym.z_obs, *sym.d_obs, *est, sym.thrust_prev, sym.side_force,
            sym.observer_start, sym.dt, sym.m, sym.g, sym.observer_bandwidth, *sym.innovation_limit)
    step = sp.lambdify(args, [*z_next, *d_next, *est_next])
    m, g, dt, w = 0.5, 9.81, 1e-3, 2.0
    d_true = np.array([0.8, -0.4, -1.5])
    eta, T, b3 = np.array([0.05, -0.02, 0.3]), 5.2, 0.1
    R = np.array(sp.lambdify(sym.eta, R_inertial_body())(*eta), float)
    a = R @ [0.0, -b3, T] / m - [0.0, 0.0, g]
    x, v, z, d, e = np.array([1.0, -2.0, 0.5]), np.array([0.3, 0.0, -0.2]), np.zeros(3), np.zeros(3), np.zeros(10)
    for k in range(20000):
        out = np.array(step(*x, *v, *eta, *z, *d, *e, T, b3, 1.0 if k == 0 else 0.0, dt, m, g, w, 1.0, 2.0), float)
        z, d, e = out[:3], out[3:6], out[6:]
        x, v = x + dt * v + dt * dt / 2 * (a + d_true), v + dt * (a + d_true)
    assert np.max(np.abs(d - d_true)) < 1e-9
    assert np.max(np.abs(e[:3] - x)) < dt * np.linalg.norm(a + d_true) / w
    assert abs(e[9] - b3) < 1e-9  # the side force it follows
