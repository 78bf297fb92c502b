/*
 * tricopter.h: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0, jinja2 3.1.6.
 * Input hash: sha256:793a84f0acdba9bf949aa704b17fadbd9bf961514806a5f59dd088e841b4c08e
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 */
/*
 * Three-rotor UAV model (Hao et al., "Modeling and Nonlinear Robust Tracking Control of a
 * Three-Rotor UAV Based on RISE Method").  Conventions: inertial frame z up, body x forward and
 * z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps body to
 * inertial; thrust T = f1 + f2 + f3 cos(delta) along +z_B; SI units, angles in radians.
 * Matrices are row-major.  No function allocates, prints or keeps state; all are reentrant.
 */
#ifndef TRICOPTER_H
#define TRICOPTER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Define TRI_SINGLE_PRECISION to build the whole library in float. */
#ifdef TRI_SINGLE_PRECISION
typedef float tri_real;
#else
typedef double tri_real;
#endif

/* Status returned by every function. */
enum tri_status {
  TRI_OK = 0,          /* success */
  TRI_ERR_NULL = 1     /* a pointer argument was NULL; nothing was written */
};

/* Vehicle parameters, read at run time: changing them needs no regeneration. */
typedef struct tri_params {
  tri_real m; /* [kg] vehicle mass */
  tri_real g; /* [m/s^2] gravitational acceleration */
  tri_real J[3]; /* [kg m^2] principal moments of inertia (Jxx, Jyy, Jzz) about the body axes */
  tri_real l; /* [m] distance of front motors 1 and 2 from the centre of mass */
  tri_real l3; /* [m] distance of the tail motor 3 from the centre of mass */
  tri_real alpha; /* [rad] angle between the line motor1-motor2 and the line motor1-origin */
  tri_real k; /* [m] anti-torque ratio mu_i / f_i of every rotor (Eq. 6) */
} tri_params;

/* Layout of the plant state x[TRI_NX] = [xi, xi_dot, eta, omega_body]. */
enum tri_state_layout {
  TRI_X_XI = 0, /* 3 entries [m]: position of the centre of mass in {I} */
  TRI_X_XI_DOT = 3, /* 3 entries [m/s]: velocity in {I} */
  TRI_X_ETA = 6, /* 3 entries [rad]: ZYX Euler angles (phi, theta, psi) */
  TRI_X_OMEGA_BODY = 9, /* 3 entries [rad/s]: angular velocity of {B} relative to {I}, in {B} */
  TRI_NX = 12
};

/* Fill *p with the default vehicle (0.5 kg, the paper's unless regenerated from another file). */
void tri_params_default(tri_params *p);

/* Eq. (1): R_inertial_body(eta): maps body vectors to {I}.
 *   in  eta[3] [rad] Euler angles (phi, theta, psi)
 *   out R[9] [-] rotation matrix {B} -> {I}, row-major
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_rotation(const tri_params *p, const tri_real eta[3], tri_real R[9]);

/* Eq. (12): M(eta) = Psi^T J Psi.
 *   in  eta[3] [rad] Euler angles (phi, theta, psi)
 *   out M[9] [kg m^2] row-major
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_mass_matrix(const tri_params *p, const tri_real eta[3], tri_real M[9]);

/* Eq. (13): C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi.
 *   in  eta[3] [rad] Euler angles (phi, theta, psi)
 *   in  eta_dot[3] [rad/s] Euler angle rates
 *   out C[9] [kg m^2/s] row-major
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_coriolis(const tri_params *p, const tri_real eta[3], const tri_real eta_dot[3], tri_real C[9]);

/* Eq. (3): rotor thrusts and servo angle -> w = [T, tau_phi, tau_theta, tau_psi].
 *   in  f[3] [N] rotor thrusts f1, f2, f3
 *   in  delta [rad] tail servo angle
 *   out w[4] [N, N m] thrust along +z_B and body torque
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_wrench(const tri_params *p, const tri_real f[3], tri_real delta, tri_real w[4]);

/* Eq. (3), inverted exactly: w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle.
 *   in  w[4] [N, N m] thrust along +z_B and body torque
 *   out f[3] [N] rotor thrusts f1, f2, f3
 *   out delta [rad] tail servo angle
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_wrench_inverse(const tri_params *p, const tri_real w[4], tri_real f[3], tri_real *delta);

/* Eqs. (1), (3), (8): 6-DOF plant x_dot = f(x, f, delta, tau_d).
 *   in  x[12] [SI] state [xi, xi_dot, eta, omega_body]
 *   in  f[3] [N] rotor thrusts f1, f2, f3
 *   in  delta [rad] tail servo angle
 *   in  tau_d[3] [N m] disturbance torque in {B}
 *   out xdot[12] [SI] state derivative
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_dynamics(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, const tri_real tau_d[3], tri_real xdot[12]);

#ifdef __cplusplus
}
#endif

#endif /* TRICOPTER_H */
