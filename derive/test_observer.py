"""The disturbance observer: its error dynamics, and that its discrete form converges to a constant
unmodelled acceleration from any start."""
import numpy as np
import sympy as sp

from tririse.derive import observer
from tririse.derive import symbols as sym
from tririse.derive.rotations import R_inertial_body


def test_error_dynamics_are_a_double_pole_at_minus_omega():
    assert observer.check_error_dynamics_are_a_double_pole()


def test_discrete_observer_finds_a_constant_disturbance():
    """xi_ddot = a + d with the previous command's a and d constant: the forward-Euler update of the
    generated form brings d_hat to d (to 1e-9 after 20 s at 1 kHz, omega_o = 2 rad/s)."""
    z_next, d_next = observer.observer_update()
    args = (*sym.xi_dot, *sym.eta, *sym.z_obs, *sym.d_obs, sym.thrust_prev, sym.side_force, sym.observer_start, sym.dt,
            sym.m, sym.g, sym.observer_bandwidth)
    step = sp.lambdify(args, [*z_next, *d_next])
    m, g, dt, w = 0.5, 9.81, 1e-3, 2.0
    d_true = np.array([0.8, -0.4, -1.5])
    eta, T, b3 = np.array([0.05, -0.02, 0.3]), 5.2, 0.1
    R = np.array(sp.lambdify(sym.eta, R_inertial_body())(*eta), float)
    a = R @ [0.0, -b3, T] / m - [0.0, 0.0, g]
    v, z, d = np.array([0.3, 0.0, -0.2]), np.zeros(3), np.zeros(3)
    for k in range(20000):
        out = step(*v, *eta, *z, *d, T, b3, 1.0 if k == 0 else 0.0, dt, m, g, w)
        z, d = np.array(out[:3], float), np.array(out[3:], float)
        v = v + dt * (a + d_true)
    assert np.max(np.abs(d - d_true)) < 1e-9
