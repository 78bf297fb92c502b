import sympy as sp

from tririse.derive import rotations as r
from tririse.derive import symbols as sym
from tririse.derive.trig import matrix_is_identically_zero


def test_rotation_is_orthonormal_with_unit_determinant():
    assert r.check_rotation_is_orthonormal()
    assert matrix_is_identically_zero(sp.Matrix([r.R_inertial_body().det() - 1]), sym.eta)


def test_body_rate_matrix_is_skew():
    assert r.check_body_rate_is_skew()


def test_psi_agrees_with_composed_angular_velocities():
    # Omega = phi_dot e1 + Rx^T theta_dot e2 + Rx^T Ry^T psi_dot e3, a second derivation.
    Rx, Ry = r.elementary_rotation(0, sym.phi), r.elementary_rotation(1, sym.theta)
    e1, e2, e3 = (sp.eye(3)[:, i] for i in range(3))
    omega = sym.phi_dot * e1 + sym.theta_dot * Rx.T * e2 + sym.psi_dot * Rx.T * Ry.T * e3
    assert matrix_is_identically_zero(omega - r.Psi() * sym.eta_dot, sym.eta)


def test_phi_inverts_psi_and_is_singular_at_vertical_pitch():
    assert matrix_is_identically_zero(r.Phi() * r.Psi() - sp.eye(3), sym.eta)
    assert matrix_is_identically_zero(sp.Matrix([r.Psi().det() - sp.cos(sym.theta)]), sym.eta)


def test_skew_is_the_cross_product_and_vee_inverts_it():
    a, b = sp.Matrix(sp.symbols("a1:4")), sp.Matrix(sp.symbols("b1:4"))
    assert sp.expand(r.skew(a) * b - a.cross(b)) == sp.zeros(3, 1)
    assert r.vee(r.skew(a)) == a
