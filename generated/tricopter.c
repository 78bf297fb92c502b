/*
 * tricopter.c: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0.
 * Input hash: sha256:4f3641e614cd689a1e01007cd6da8f407ce64dd3b30f990f1d753c6a82a8f157
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 * SPDX-License-Identifier: MIT (the generated code may be embedded in any firmware)
 */
#include "tricopter.h"

#include <math.h>

/* Maths in the precision of tri_real (and TRI_C literals, tricopter.h), so float builds do no
 * double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
#define TRI_SQRT sqrtf
#define TRI_SIN sinf
#define TRI_COS cosf
#define TRI_TAN tanf
#define TRI_ASIN asinf
#define TRI_ACOS acosf
#define TRI_ATAN atanf
#define TRI_ATAN2 atan2f
#define TRI_EXP expf
#define TRI_LOG logf
#define TRI_POW powf
#define TRI_FABS fabsf
#define TRI_FMIN fminf
#define TRI_FMAX fmaxf
#define TRI_FLOOR floorf
#define TRI_CEIL ceilf
#define TRI_TANH tanhf
#else
#define TRI_SQRT sqrt
#define TRI_SIN sin
#define TRI_COS cos
#define TRI_TAN tan
#define TRI_ASIN asin
#define TRI_ACOS acos
#define TRI_ATAN atan
#define TRI_ATAN2 atan2
#define TRI_EXP exp
#define TRI_LOG log
#define TRI_POW pow
#define TRI_FABS fabs
#define TRI_FMIN fmin
#define TRI_FMAX fmax
#define TRI_FLOOR floor
#define TRI_CEIL ceil
#define TRI_TANH tanh
#endif

/* 0 x is 0 for every finite x and NaN for NaN and +-Inf, so one comparison of the sum tests a
 * whole struct for finiteness (all_finite below), at two flops a member. */

void tri_params_default(tri_params *p) {
  if (!p) return;
  p->m = TRI_C(0.5);
  p->g = TRI_C(9.81);
  p->J[0] = TRI_C(0.002);
  p->J[1] = TRI_C(0.0083);
  p->J[2] = TRI_C(0.0082);
  p->l = TRI_C(0.16);
  p->l3 = TRI_C(0.25);
  p->alpha = TRI_C(0.4537856055185257);
  p->k = TRI_C(0.016);
  p->f_min = TRI_C(0.0);
  p->f_max = TRI_C(4.0);
  p->delta_max = TRI_C(0.5235987755982988);
  p->delta_rate_max = TRI_C(10.471975511965978);
}

void tri_gains_default(tri_gains *g) {
  if (!g) return;
  g->K_xi[0] = TRI_C(4.0);
  g->K_xi[1] = TRI_C(0.0);
  g->K_xi[2] = TRI_C(0.0);
  g->K_xi[3] = TRI_C(4.0);
  g->K_xi[4] = TRI_C(0.0);
  g->K_xi[5] = TRI_C(0.0);
  g->K_xi[6] = TRI_C(0.0);
  g->K_xi[7] = TRI_C(4.0);
  g->K_xi[8] = TRI_C(0.0);
  g->K_xi[9] = TRI_C(0.0);
  g->K_xi[10] = TRI_C(4.0);
  g->K_xi[11] = TRI_C(0.0);
  g->K_xi[12] = TRI_C(0.0);
  g->K_xi[13] = TRI_C(0.0);
  g->K_xi[14] = TRI_C(4.0);
  g->K_xi[15] = TRI_C(0.0);
  g->K_xi[16] = TRI_C(0.0);
  g->K_xi[17] = TRI_C(4.0);
  g->alpha[0] = TRI_C(5.0);
  g->alpha[1] = TRI_C(5.0);
  g->alpha[2] = TRI_C(5.0);
  g->beta[0] = TRI_C(2.0);
  g->beta[1] = TRI_C(2.0);
  g->beta[2] = TRI_C(2.0);
  g->k_s[0] = TRI_C(19.0);
  g->k_s[1] = TRI_C(19.0);
  g->k_s[2] = TRI_C(19.0);
  g->h[0] = TRI_C(25.0);
  g->h[1] = TRI_C(3.5);
  g->h[2] = TRI_C(2.5);
  g->envelope = TRI_C(1.0);
  g->tilt_max = TRI_C(0.6981317007977318);
  g->thrust_range[0] = TRI_C(0.15);
  g->thrust_range[1] = TRI_C(0.9);
  g->observer = TRI_C(4.0);
  g->filter_hz[0] = TRI_C(2.0);
  g->filter_hz[1] = TRI_C(2.0);
  g->filter_hz[2] = TRI_C(30.0);
  g->filter_hz[3] = TRI_C(15.0);
  g->motor_lead[0] = TRI_C(0.03);
  g->motor_lead[1] = TRI_C(0.005);
}

/* Eq. (1): R_inertial_body(eta): maps body vectors to {I}.  CasADi: 35 instructions, 23 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_rotation_body(const tri_params *p, const tri_real eta[3], tri_real R[9]) {
  (void)p;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
    a0 = eta[2];
    a1 = TRI_COS(a0);
    a2 = eta[1];
    a3 = TRI_COS(a2);
    a4 = a1*a3;
    R[0] = a4;
    a2 = TRI_SIN(a2);
    a4 = eta[0];
    a5 = TRI_SIN(a4);
    a6 = a1*a5;
    a7 = a2*a6;
    a4 = TRI_COS(a4);
    a0 = TRI_SIN(a0);
    a8 = a4*a0;
    a7 = a7-a8;
    R[1] = a7;
    a7 = a0*a5;
    a1 = a1*a4;
    a9 = a2*a1;
    a9 = a7+a9;
    R[2] = a9;
    a0 = a3*a0;
    R[3] = a0;
    a7 = a2*a7;
    a1 = a1+a7;
    R[4] = a1;
    a8 = a8*a2;
    a8 = a8-a6;
    R[5] = a8;
    a2 = -a2;
    R[6] = a2;
    a5 = a3*a5;
    R[7] = a5;
    a3 = a3*a4;
    R[8] = a3;
  }
  return TRI_OK;
}

int tri_rotation(const tri_params *p, const tri_real eta[3], tri_real R[9]) {
  if (!p || !eta || !R) return TRI_ERR_NULL;
  return tri_rotation_body(p, eta, R);
}

/* Eq. (12): M(eta) = Psi^T J Psi.  CasADi: 39 instructions, 24 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_mass_matrix_body(const tri_params *p, const tri_real eta[3], tri_real M[9]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11;
    a0 = p->J[0];
    M[0] = a0;
    a1 = TRI_C(0.0);
    M[1] = a1;
    a2 = eta[1];
    a3 = TRI_SIN(a2);
    a4 = a3*a0;
    a4 = -a4;
    M[2] = a4;
    M[3] = a1;
    a1 = eta[0];
    a5 = TRI_COS(a1);
    a6 = a5*a5;
    a7 = p->J[1];
    a8 = a6*a7;
    a1 = TRI_SIN(a1);
    a9 = a1*a1;
    a10 = p->J[2];
    a11 = a9*a10;
    a8 = a8+a11;
    M[4] = a8;
    a5 = a5*a1;
    a2 = TRI_COS(a2);
    a5 = a5*a2;
    a1 = a7-a10;
    a5 = a5*a1;
    M[5] = a5;
    M[6] = a4;
    M[7] = a5;
    a3 = a3*a3;
    a0 = a0*a3;
    a2 = a2*a2;
    a6 = a6*a2;
    a6 = a6*a10;
    a0 = a0+a6;
    a9 = a9*a2;
    a9 = a9*a7;
    a0 = a0+a9;
    M[8] = a0;
  }
  return TRI_OK;
}

int tri_mass_matrix(const tri_params *p, const tri_real eta[3], tri_real M[9]) {
  if (!p || !eta || !M) return TRI_ERR_NULL;
  return tri_mass_matrix_body(p, eta, M);
}

/* Eq. (13): C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi.  CasADi: 117 instructions, 99 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_coriolis_body(const tri_params *p, const tri_real eta[3], const tri_real eta_dot[3], tri_real C[9]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21;
    a0 = TRI_C(0.0);
    C[0] = a0;
    a0 = eta[0];
    a1 = TRI_COS(a0);
    a0 = TRI_SIN(a0);
    a2 = a1*a0;
    a3 = eta_dot[1];
    a4 = a2*a3;
    a5 = p->J[1];
    a4 = a4*a5;
    a6 = p->J[2];
    a7 = a3*a6;
    a8 = a7*a2;
    a4 = a4-a8;
    a8 = eta[1];
    a9 = TRI_COS(a8);
    a10 = eta_dot[2];
    a11 = a9*a10;
    a12 = a1*a1;
    a13 = a11*a12;
    a13 = a13*a5;
    a4 = a4-a13;
    a13 = a0*a0;
    a14 = a11*a13;
    a14 = a14*a6;
    a4 = a4-a14;
    C[1] = a4;
    a4 = a3*a5;
    a14 = a13*a4;
    a7 = a12*a7;
    a15 = a14+a7;
    a16 = a11*a2;
    a17 = a16*a6;
    a15 = a15+a17;
    a17 = p->J[0];
    a18 = a3*a17;
    a15 = a15-a18;
    a16 = a16*a5;
    a15 = a15-a16;
    a15 = a9*a15;
    C[2] = a15;
    a11 = a11*a17;
    C[3] = a11;
    a11 = eta_dot[0];
    a15 = a11+a11;
    a16 = a15*a6;
    a8 = TRI_SIN(a8);
    a19 = a8*a10;
    a20 = a19*a5;
    a16 = a16+a20;
    a20 = a15*a5;
    a16 = a16-a20;
    a21 = a19*a6;
    a16 = a16-a21;
    a16 = a2*a16;
    C[4] = a16;
    a16 = a9*a8;
    a21 = a16*a12;
    a21 = a21*a10;
    a21 = a21*a6;
    a16 = a16*a13;
    a16 = a16*a10;
    a16 = a16*a5;
    a21 = a21+a16;
    a16 = a8*a2;
    a16 = a16*a4;
    a4 = a9*a11;
    a10 = a4*a12;
    a10 = a10*a6;
    a16 = a16+a10;
    a4 = a4*a13;
    a4 = a4*a5;
    a16 = a16+a4;
    a4 = a9*a12;
    a4 = a4*a11;
    a4 = a4*a5;
    a16 = a16-a4;
    a4 = a9*a13;
    a4 = a4*a11;
    a4 = a4*a6;
    a16 = a16-a4;
    a1 = a8*a1;
    a1 = a1*a0;
    a1 = a1*a3;
    a1 = a1*a6;
    a16 = a16-a1;
    a21 = a21-a16;
    a19 = a19*a17;
    a19 = a9*a19;
    a17 = a19*a12;
    a21 = a21-a17;
    a19 = a19*a13;
    a21 = a21-a19;
    C[5] = a21;
    a21 = a9*a18;
    a21 = -a21;
    C[6] = a21;
    a16 = -a16;
    C[7] = a16;
    a18 = a8*a18;
    a2 = a9*a2;
    a20 = a20*a2;
    a20 = a18+a20;
    a12 = a18*a12;
    a20 = a20+a12;
    a18 = a18*a13;
    a20 = a20+a18;
    a8 = a8+a8;
    a14 = a14*a8;
    a20 = a20-a14;
    a7 = a7*a8;
    a20 = a20-a7;
    a15 = a15*a2;
    a15 = a15*a6;
    a20 = a20-a15;
    a9 = a9*a20;
    C[8] = a9;
  }
  return TRI_OK;
}

int tri_coriolis(const tri_params *p, const tri_real eta[3], const tri_real eta_dot[3], tri_real C[9]) {
  if (!p || !eta || !eta_dot || !C) return TRI_ERR_NULL;
  return tri_coriolis_body(p, eta, eta_dot, C);
}

/* Eq. (3): rotor thrusts and servo angle -> w = [T, tau_phi, tau_theta, tau_psi].  CasADi: 38 instructions, 26 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_wrench_body(const tri_params *p, const tri_real f[3], tri_real delta, tri_real wrench[4]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8;
    a0 = f[0];
    a1 = f[1];
    a2 = a0+a1;
    a3 = delta;
    a4 = TRI_COS(a3);
    a5 = f[2];
    a4 = a4*a5;
    a2 = a2+a4;
    wrench[0] = a2;
    a2 = p->l;
    a6 = a0-a1;
    a6 = a2*a6;
    a7 = p->alpha;
    a8 = TRI_COS(a7);
    a6 = a6*a8;
    wrench[1] = a6;
    a6 = p->l3;
    a8 = a4*a6;
    a7 = TRI_SIN(a7);
    a2 = a2*a7;
    a7 = a2*a0;
    a8 = a8-a7;
    a2 = a2*a1;
    a8 = a8-a2;
    a3 = TRI_SIN(a3);
    a3 = a3*a5;
    a5 = p->k;
    a2 = a3*a5;
    a8 = a8-a2;
    wrench[2] = a8;
    a4 = a4*a5;
    a3 = a3*a6;
    a4 = a4+a3;
    a0 = a0*a5;
    a4 = a4-a0;
    a1 = a1*a5;
    a4 = a4-a1;
    wrench[3] = a4;
  }
  return TRI_OK;
}

int tri_wrench(const tri_params *p, const tri_real f[3], tri_real delta, tri_real wrench[4]) {
  if (!p || !f || !wrench) return TRI_ERR_NULL;
  return tri_wrench_body(p, f, delta, wrench);
}

/* Eq. (3), inverted exactly: w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle.  CasADi: 76 instructions, 64 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_wrench_inverse_body(const tri_params *p, const tri_real wrench[4], tri_real f[3], tri_real *delta) {
  tri_real probe; /* the sum of the results the others reach (codegen/nonfinite.py): finite if they all are */
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19;
    a0 = p->l;
    a1 = p->alpha;
    a2 = TRI_SIN(a1);
    a2 = a0*a2;
    a3 = p->l3;
    a4 = a2*a3;
    a5 = a3*a3;
    a6 = a4+a5;
    a7 = p->k;
    a8 = a7*a7;
    a9 = a8+a8;
    a6 = a6+a9;
    a10 = TRI_C(1.0)/a6;
    a1 = TRI_COS(a1);
    a11 = a1+a1;
    a11 = a11*a0;
    a10 = a10/a11;
    a11 = wrench[1];
    a12 = a4*a11;
    a13 = a5*a11;
    a12 = a12+a13;
    a9 = a9*a11;
    a12 = a12+a9;
    a9 = wrench[0];
    a11 = a8*a9;
    a13 = a1*a0;
    a14 = a11*a13;
    a14 = a12+a14;
    a15 = a13*a5;
    a15 = a15*a9;
    a14 = a14+a15;
    a15 = wrench[3];
    a16 = a15*a7;
    a17 = a13*a16;
    a14 = a14-a17;
    a18 = wrench[2];
    a19 = a18*a3;
    a13 = a13*a19;
    a14 = a14-a13;
    a14 = a10*a14;
    f[0] = a14;
    probe = a14;
    a8 = a8*a1;
    a8 = a8*a9;
    a8 = a8*a0;
    a1 = a1*a5;
    a1 = a1*a9;
    a1 = a1*a0;
    a8 = a8+a1;
    a8 = a8-a12;
    a8 = a8-a17;
    a8 = a8-a13;
    a10 = a10*a8;
    f[1] = a10;
    probe += a10;
    a11 = a11+a16;
    a11 = a11+a19;
    a4 = a4*a9;
    a11 = a11+a4;
    a4 = a11*a11;
    a19 = a2*a15;
    a9 = a9*a7;
    a16 = a9*a3;
    a19 = a19+a16;
    a15 = a15*a3;
    a19 = a19+a15;
    a2 = a2*a9;
    a19 = a19-a2;
    a18 = a18+a18;
    a18 = a18*a7;
    a19 = a19-a18;
    a18 = a19*a19;
    a4 = a4+a18;
    a4 = TRI_SQRT(a4);
    a4 = a4/a6;
    f[2] = a4;
    probe += a4;
    a19 = TRI_ATAN2(a19,a11);
    *delta = a19;
    probe += a19;
  }
  if (!(probe - probe == TRI_C(0.0))) return TRI_ERR_NUMERIC;
  return TRI_OK;
}

int tri_wrench_inverse(const tri_params *p, const tri_real wrench[4], tri_real f[3], tri_real *delta) {
  if (!p || !wrench || !f || !delta) return TRI_ERR_NULL;
  return tri_wrench_inverse_body(p, wrench, f, delta);
}

/* Eqs. (1), (3), (8): 6-DOF plant x_dot = f(x, f, delta, tau_d).  CasADi: 130 instructions, 93 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_dynamics_body(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, const tri_real tau_d[3], tri_real xdot[12]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15;
    a0 = x[3];
    xdot[0] = a0;
    a0 = x[4];
    xdot[1] = a0;
    a0 = x[5];
    xdot[2] = a0;
    a0 = delta;
    a1 = TRI_COS(a0);
    a2 = f[2];
    a1 = a1*a2;
    a3 = f[0];
    a4 = a1+a3;
    a5 = f[1];
    a4 = a4+a5;
    a6 = x[6];
    a7 = TRI_SIN(a6);
    a8 = x[8];
    a9 = TRI_SIN(a8);
    a10 = a7*a9;
    a11 = x[7];
    a12 = TRI_SIN(a11);
    a6 = TRI_COS(a6);
    a8 = TRI_COS(a8);
    a13 = a6*a8;
    a14 = a12*a13;
    a14 = a10+a14;
    a14 = a4*a14;
    a0 = TRI_SIN(a0);
    a2 = a2*a0;
    a8 = a7*a8;
    a0 = a8*a12;
    a15 = a9*a6;
    a0 = a0-a15;
    a0 = a2*a0;
    a14 = a14-a0;
    a0 = p->m;
    a14 = a14/a0;
    xdot[3] = a14;
    a9 = a9*a12;
    a9 = a9*a6;
    a9 = a9-a8;
    a9 = a4*a9;
    a10 = a10*a12;
    a13 = a13+a10;
    a13 = a2*a13;
    a9 = a9-a13;
    a9 = a9/a0;
    xdot[4] = a9;
    a11 = TRI_COS(a11);
    a0 = a11/a0;
    a4 = a4*a6;
    a9 = a7*a2;
    a4 = a4-a9;
    a0 = a0*a4;
    a4 = p->g;
    a0 = a0-a4;
    xdot[5] = a0;
    a0 = x[9];
    a4 = x[10];
    a9 = a7*a4;
    a12 = a12/a11;
    a13 = a9*a12;
    a13 = a0+a13;
    a10 = x[11];
    a8 = a6*a10;
    a12 = a12*a8;
    a13 = a13+a12;
    xdot[6] = a13;
    a6 = a6*a4;
    a7 = a7*a10;
    a6 = a6-a7;
    xdot[7] = a6;
    a9 = a9+a8;
    a9 = a9/a11;
    xdot[8] = a9;
    a9 = tau_d[0];
    a11 = p->l;
    a8 = p->alpha;
    a6 = TRI_COS(a8);
    a6 = a11*a6;
    a7 = a6*a3;
    a9 = a9+a7;
    a7 = a4*a10;
    a13 = p->J[1];
    a12 = a7*a13;
    a9 = a9+a12;
    a6 = a6*a5;
    a9 = a9-a6;
    a6 = p->J[2];
    a7 = a7*a6;
    a9 = a9-a7;
    a7 = p->J[0];
    a9 = a9/a7;
    xdot[9] = a9;
    a9 = tau_d[1];
    a12 = p->l3;
    a14 = a1*a12;
    a9 = a9+a14;
    a10 = a0*a10;
    a14 = a10*a6;
    a9 = a9+a14;
    a14 = p->k;
    a15 = a2*a14;
    a9 = a9-a15;
    a8 = TRI_SIN(a8);
    a11 = a11*a8;
    a8 = a11*a3;
    a9 = a9-a8;
    a11 = a11*a5;
    a9 = a9-a11;
    a10 = a10*a7;
    a9 = a9-a10;
    a9 = a9/a13;
    xdot[10] = a9;
    a9 = tau_d[2];
    a2 = a2*a12;
    a9 = a9+a2;
    a0 = a0*a4;
    a7 = a0*a7;
    a9 = a9+a7;
    a1 = a1*a14;
    a9 = a9+a1;
    a0 = a0*a13;
    a9 = a9-a0;
    a3 = a3*a14;
    a9 = a9-a3;
    a5 = a5*a14;
    a9 = a9-a5;
    a9 = a9/a6;
    xdot[11] = a9;
  }
  return TRI_OK;
}

int tri_dynamics(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, const tri_real tau_d[3], tri_real xdot[12]) {
  if (!p || !x || !f || !tau_d || !xdot) return TRI_ERR_NULL;
  return tri_dynamics_body(p, x, f, delta, tau_d, xdot);
}

/* Eq. (3), as vectors: rotor thrusts and servo angle -> body force F_B (with the tail's side force) and torque.  CasADi: 42 instructions, 27 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_rotor_forces_body(const tri_params *p, const tri_real f[3], tri_real delta, tri_real F_B[3], tri_real tau_B[3]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
    a0 = TRI_C(0.0);
    F_B[0] = a0;
    a0 = delta;
    a1 = TRI_SIN(a0);
    a2 = f[2];
    a1 = a1*a2;
    a3 = -a1;
    F_B[1] = a3;
    a3 = f[0];
    a4 = f[1];
    a5 = a3+a4;
    a0 = TRI_COS(a0);
    a0 = a0*a2;
    a5 = a5+a0;
    F_B[2] = a5;
    a5 = p->l;
    a2 = a3-a4;
    a2 = a5*a2;
    a6 = p->alpha;
    a7 = TRI_COS(a6);
    a2 = a2*a7;
    tau_B[0] = a2;
    a2 = p->l3;
    a7 = a0*a2;
    a8 = p->k;
    a9 = a1*a8;
    a7 = a7-a9;
    a6 = TRI_SIN(a6);
    a5 = a5*a6;
    a6 = a5*a3;
    a7 = a7-a6;
    a5 = a5*a4;
    a7 = a7-a5;
    tau_B[1] = a7;
    a1 = a1*a2;
    a0 = a0*a8;
    a1 = a1+a0;
    a3 = a3*a8;
    a1 = a1-a3;
    a4 = a4*a8;
    a1 = a1-a4;
    tau_B[2] = a1;
  }
  return TRI_OK;
}

int tri_rotor_forces(const tri_params *p, const tri_real f[3], tri_real delta, tri_real F_B[3], tri_real tau_B[3]) {
  if (!p || !f || !F_B || !tau_B) return TRI_ERR_NULL;
  return tri_rotor_forces_body(p, f, delta, F_B, tau_B);
}

/* Eqs. (1), (8): rigid body x_dot = f(x, F_B, tau_B) under a body wrench.  CasADi: 102 instructions, 70 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_rigid_body_body(const tri_params *p, const tri_real x[12], const tri_real F_B[3], const tri_real tau_B[3], tri_real xdot[12]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14;
    a0 = x[3];
    xdot[0] = a0;
    a0 = x[4];
    xdot[1] = a0;
    a0 = x[5];
    xdot[2] = a0;
    a0 = x[7];
    a1 = TRI_COS(a0);
    a2 = F_B[0];
    a3 = a1*a2;
    a4 = x[8];
    a5 = TRI_COS(a4);
    a6 = a3*a5;
    a7 = F_B[1];
    a0 = TRI_SIN(a0);
    a8 = x[6];
    a9 = TRI_SIN(a8);
    a10 = a5*a9;
    a11 = a0*a10;
    a8 = TRI_COS(a8);
    a4 = TRI_SIN(a4);
    a12 = a8*a4;
    a11 = a11-a12;
    a11 = a7*a11;
    a6 = a6+a11;
    a11 = F_B[2];
    a13 = a4*a9;
    a5 = a8*a5;
    a14 = a0*a5;
    a14 = a13+a14;
    a14 = a11*a14;
    a6 = a6+a14;
    a14 = p->m;
    a6 = a6/a14;
    xdot[3] = a6;
    a3 = a3*a4;
    a13 = a0*a13;
    a5 = a5+a13;
    a5 = a7*a5;
    a3 = a3+a5;
    a12 = a12*a0;
    a12 = a12-a10;
    a12 = a11*a12;
    a3 = a3+a12;
    a3 = a3/a14;
    xdot[4] = a3;
    a3 = a8*a1;
    a3 = a3*a11;
    a11 = a9*a1;
    a11 = a11*a7;
    a3 = a3+a11;
    a2 = a0*a2;
    a3 = a3-a2;
    a3 = a3/a14;
    a14 = p->g;
    a3 = a3-a14;
    xdot[5] = a3;
    a3 = x[9];
    a14 = x[10];
    a2 = a9*a14;
    a0 = a0/a1;
    a11 = a2*a0;
    a11 = a3+a11;
    a7 = x[11];
    a12 = a8*a7;
    a0 = a0*a12;
    a11 = a11+a0;
    xdot[6] = a11;
    a8 = a8*a14;
    a9 = a9*a7;
    a8 = a8-a9;
    xdot[7] = a8;
    a2 = a2+a12;
    a2 = a2/a1;
    xdot[8] = a2;
    a2 = tau_B[0];
    a1 = a14*a7;
    a12 = p->J[1];
    a8 = a1*a12;
    a2 = a2+a8;
    a8 = p->J[2];
    a1 = a1*a8;
    a2 = a2-a1;
    a1 = p->J[0];
    a2 = a2/a1;
    xdot[9] = a2;
    a2 = tau_B[1];
    a7 = a3*a7;
    a9 = a7*a8;
    a2 = a2+a9;
    a7 = a7*a1;
    a2 = a2-a7;
    a2 = a2/a12;
    xdot[10] = a2;
    a2 = tau_B[2];
    a3 = a3*a14;
    a1 = a3*a1;
    a2 = a2+a1;
    a3 = a3*a12;
    a2 = a2-a3;
    a2 = a2/a8;
    xdot[11] = a2;
  }
  return TRI_OK;
}

int tri_rigid_body(const tri_params *p, const tri_real x[12], const tri_real F_B[3], const tri_real tau_B[3], tri_real xdot[12]) {
  if (!p || !x || !F_B || !tau_B || !xdot) return TRI_ERR_NULL;
  return tri_rigid_body_body(p, x, F_B, tau_B, xdot);
}

/* Eq. (3) inverted, linear part: the matrix A^-1 with (f1, f2, f3 cos(delta), f3 sin(delta)) = A^-1 (T, tau); tri_controller_init computes it once.  CasADi: 52 instructions, 28 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_allocation_inverse_body(const tri_params *p, tri_real A_inv[16]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10;
    a0 = p->l3;
    a1 = a0*a0;
    a2 = p->k;
    a3 = a2*a2;
    a4 = a1+a3;
    a5 = p->l;
    a6 = p->alpha;
    a7 = TRI_SIN(a6);
    a7 = a5*a7;
    a8 = a7*a0;
    a1 = a1+a8;
    a9 = a3+a3;
    a1 = a1+a9;
    a4 = a4/a1;
    a9 = TRI_C(2.0);
    a4 = a4/a9;
    A_inv[0] = a4;
    a5 = a5+a5;
    a6 = TRI_COS(a6);
    a5 = a5*a6;
    a5 = TRI_C(1.0)/a5;
    A_inv[1] = a5;
    a6 = (-TRI_C(0.5));
    a9 = a0/a1;
    a10 = a6*a9;
    A_inv[2] = a10;
    a2 = a2/a1;
    a6 = a6*a2;
    A_inv[3] = a6;
    A_inv[4] = a4;
    a5 = -a5;
    A_inv[5] = a5;
    A_inv[6] = a10;
    A_inv[7] = a6;
    a3 = a3+a8;
    a3 = a3/a1;
    A_inv[8] = a3;
    a3 = TRI_C(0.0);
    A_inv[9] = a3;
    A_inv[10] = a9;
    A_inv[11] = a2;
    a9 = a7-a0;
    a9 = a2*a9;
    a9 = -a9;
    A_inv[12] = a9;
    A_inv[13] = a3;
    a3 = (-TRI_C(2.0));
    a3 = a3*a2;
    A_inv[14] = a3;
    a7 = a7+a0;
    a7 = a7/a1;
    A_inv[15] = a7;
  }
  return TRI_OK;
}

int tri_allocation_inverse(const tri_params *p, tri_real A_inv[16]) {
  if (!p || !A_inv) return TRI_ERR_NULL;
  return tri_allocation_inverse_body(p, A_inv);
}

/* Eq. (3) rows T, tau_phi, tau_theta, inverted at a fixed servo angle: the matrix F(delta) with (f1, f2, f3) = F (T, tau_phi, tau_theta); the saturating allocation of tri_controller_step uses it once delta is at a limit.  CasADi: 37 instructions, 21 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_allocation_fixed_servo_body(const tri_params *p, tri_real delta, tri_real F[9]) {
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7;
    a0 = delta;
    a1 = TRI_SIN(a0);
    a2 = p->k;
    a1 = a1*a2;
    a0 = TRI_COS(a0);
    a2 = p->l3;
    a2 = a0*a2;
    a1 = a1-a2;
    a2 = p->l;
    a3 = p->alpha;
    a4 = TRI_SIN(a3);
    a4 = a2*a4;
    a5 = a0*a4;
    a5 = a1-a5;
    a6 = TRI_C(1.0)/a5;
    a7 = TRI_C(2.0);
    a7 = a6/a7;
    a1 = a7*a1;
    F[0] = a1;
    a2 = a2+a2;
    a3 = TRI_COS(a3);
    a2 = a2*a3;
    a2 = TRI_C(1.0)/a2;
    F[1] = a2;
    a0 = a0*a7;
    F[2] = a0;
    F[3] = a1;
    a2 = -a2;
    F[4] = a2;
    F[5] = a0;
    a4 = a4/a5;
    a4 = -a4;
    F[6] = a4;
    a4 = TRI_C(0.0);
    F[7] = a4;
    a6 = -a6;
    F[8] = a6;
  }
  return TRI_OK;
}

int tri_allocation_fixed_servo(const tri_params *p, tri_real delta, tri_real F[9]) {
  if (!p || !F) return TRI_ERR_NULL;
  return tri_allocation_fixed_servo_body(p, delta, F);
}

/* Not in the paper: the thrust and tilt envelope (derive/envelope.py): the vertical acceleration range and tan(tilt_max) of the thrust and tilt envelope; tri_controller_init computes them once.  CasADi: 16 instructions, 7 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_envelope_limits_body(const tri_params *p, const tri_gains *gains, tri_real limits[3]) {
  {
    tri_real a0, a1, a2;
    a0 = TRI_C(3.0);
    a1 = p->f_max;
    a0 = a0*a1;
    a1 = p->m;
    a0 = a0/a1;
    a1 = gains->thrust_range[0];
    a1 = a0*a1;
    limits[0] = a1;
    a1 = gains->thrust_range[1];
    a0 = a0*a1;
    a1 = gains->tilt_max;
    a2 = TRI_COS(a1);
    a0 = a0*a2;
    limits[1] = a0;
    a1 = TRI_TAN(a1);
    limits[2] = a1;
  }
  return TRI_OK;
}

int tri_envelope_limits(const tri_params *p, const tri_gains *gains, tri_real limits[3]) {
  if (!p || !gains || !limits) return TRI_ERR_NULL;
  return tri_envelope_limits_body(p, gains, limits);
}

/* Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted: one controller step before saturation: disturbance observer, outer loop, envelope, reference attitude and rates, filtered error, RISE law, feedback-linearising torque, exact inverse allocation, and the next RISE and observer states.  CasADi: 632 instructions, 493 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_controller_update_body(const tri_params *p, const tri_gains *gains, const tri_measurement *y, const tri_reference *r, const tri_real A_inv[16], const tri_real limits[3], tri_real side_force, tri_real thrust_prev, const tri_real w[3], const tri_real z[3], const tri_real d[3], tri_real first, tri_real fresh, tri_real dt, tri_command *cmd, tri_update *next) {
  tri_real probe; /* the sum of the results the others reach (codegen/nonfinite.py): finite if they all are */
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23, a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35, a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47, a48, a49, a50, a51, a52, a53, a54, a55, a56, a57, a58, a59, a60, a61, a62, a63, a64, a65, a66, a67, a68, a69, a70, a71, a72, a73, a74, a75, a76, a77, a78, a79, a80, a81, a82, a83, a84, a85, a86, a87, a88, a89, a90, a91, a92, a93, a94, a95, a96, a97, a98;
    a0 = A_inv[0];
    a1 = p->m;
    a2 = TRI_C(0.5);
    a3 = gains->envelope;
    a2 = (tri_real)(a2<a3);
    a3 = r->xi_d_ddot[2];
    a4 = d[2];
    a5 = a3-a4;
    a6 = y->xi[0];
    a7 = r->xi_d[0];
    a6 = a6-a7;
    a7 = gains->K_xi[12];
    a8 = a6*a7;
    a5 = a5-a8;
    a8 = y->xi[1];
    a9 = r->xi_d[1];
    a8 = a8-a9;
    a9 = gains->K_xi[13];
    a10 = a8*a9;
    a5 = a5-a10;
    a10 = y->xi[2];
    a11 = r->xi_d[2];
    a10 = a10-a11;
    a11 = gains->K_xi[14];
    a12 = a10*a11;
    a5 = a5-a12;
    a12 = y->xi_dot[0];
    a13 = r->xi_d_dot[0];
    a13 = a12-a13;
    a14 = gains->K_xi[15];
    a15 = a13*a14;
    a5 = a5-a15;
    a15 = y->xi_dot[1];
    a16 = r->xi_d_dot[1];
    a16 = a15-a16;
    a17 = gains->K_xi[16];
    a18 = a16*a17;
    a5 = a5-a18;
    a18 = y->xi_dot[2];
    a19 = r->xi_d_dot[2];
    a19 = a18-a19;
    a20 = gains->K_xi[17];
    a21 = a19*a20;
    a5 = a5-a21;
    a21 = p->g;
    a5 = a5+a21;
    a22 = limits[0];
    a23 = (tri_real)(a5<a22);
    a24 = (tri_real)((a2!=TRI_C(0.0))&&(a23!=TRI_C(0.0)));
    a22 = (a24!=TRI_C(0.0)?a22:TRI_C(0.0));
    a24 = (tri_real)(!(a24!=TRI_C(0.0)));
    a25 = limits[1];
    a26 = (tri_real)(a25<a5);
    a27 = (tri_real)((a2!=TRI_C(0.0))&&(a26!=TRI_C(0.0)));
    a25 = (a27!=TRI_C(0.0)?a25:TRI_C(0.0));
    a27 = (tri_real)(!(a27!=TRI_C(0.0)));
    a27 = (a27!=TRI_C(0.0)?a5:TRI_C(0.0));
    a25 = a25+a27;
    a24 = (a24!=TRI_C(0.0)?a25:TRI_C(0.0));
    a22 = a22+a24;
    a24 = limits[2];
    a25 = a22*a24;
    a27 = r->psi_d;
    a5 = TRI_SIN(a27);
    a28 = r->xi_d_ddot[0];
    a29 = d[0];
    a30 = a28-a29;
    a31 = gains->K_xi[0];
    a32 = a6*a31;
    a30 = a30-a32;
    a32 = gains->K_xi[1];
    a33 = a8*a32;
    a30 = a30-a33;
    a33 = gains->K_xi[2];
    a34 = a10*a33;
    a30 = a30-a34;
    a34 = gains->K_xi[3];
    a35 = a13*a34;
    a30 = a30-a35;
    a35 = gains->K_xi[4];
    a36 = a16*a35;
    a30 = a30-a36;
    a36 = gains->K_xi[5];
    a37 = a19*a36;
    a30 = a30-a37;
    a37 = a5*a30;
    a38 = TRI_COS(a27);
    a39 = r->xi_d_ddot[1];
    a40 = d[1];
    a41 = a39-a40;
    a42 = gains->K_xi[6];
    a6 = a6*a42;
    a41 = a41-a6;
    a6 = gains->K_xi[7];
    a8 = a8*a6;
    a41 = a41-a8;
    a8 = gains->K_xi[8];
    a10 = a10*a8;
    a41 = a41-a10;
    a10 = gains->K_xi[9];
    a43 = a13*a10;
    a41 = a41-a43;
    a43 = gains->K_xi[10];
    a44 = a16*a43;
    a41 = a41-a44;
    a44 = gains->K_xi[11];
    a45 = a19*a44;
    a41 = a41-a45;
    a45 = a38*a41;
    a46 = a37-a45;
    a47 = a46*a46;
    a41 = a5*a41;
    a30 = a38*a30;
    a48 = a41+a30;
    a49 = a48*a48;
    a47 = a47+a49;
    a49 = TRI_SQRT(a47);
    a50 = (tri_real)(a25<a49);
    a51 = (tri_real)((a50!=TRI_C(0.0))&&(a2!=TRI_C(0.0)));
    a52 = a25/a49;
    a53 = (a51!=TRI_C(0.0)?a52:TRI_C(0.0));
    a51 = (tri_real)(!(a51!=TRI_C(0.0)));
    a54 = TRI_C(1.0);
    a51 = (a51!=TRI_C(0.0)?a54:TRI_C(0.0));
    a53 = a53+a51;
    a51 = a53*a46;
    a55 = a51*a51;
    a53 = a53*a48;
    a56 = a53*a53;
    a57 = a22*a22;
    a58 = a56+a57;
    a59 = a55+a58;
    a59 = TRI_SQRT(a59);
    a59 = a1*a59;
    a0 = a0*a59;
    a60 = A_inv[1];
    a61 = y->omega_body[1];
    a62 = y->omega_body[2];
    a63 = a61*a62;
    a64 = p->J[2];
    a65 = a63*a64;
    a66 = p->J[0];
    a67 = w[0];
    a68 = y->omega_body[0];
    a69 = y->eta[1];
    a70 = TRI_SIN(a69);
    a71 = y->eta[0];
    a72 = TRI_SIN(a71);
    a73 = TRI_COS(a69);
    a74 = a72/a73;
    a74 = a74*a61;
    a75 = a70*a74;
    a75 = a68+a75;
    a76 = TRI_COS(a71);
    a77 = a76/a73;
    a77 = a77*a62;
    a78 = a70*a77;
    a75 = a75+a78;
    a78 = gains->alpha[0];
    a79 = TRI_SQRT(a58);
    a80 = a51/a79;
    a80 = TRI_ATAN(a80);
    a71 = a71-a80;
    a78 = a78*a71;
    a75 = a75+a78;
    a50 = (tri_real)((a2!=TRI_C(0.0))&&(a50!=TRI_C(0.0)));
    a78 = (tri_real)((a2!=TRI_C(0.0))||(a23!=TRI_C(0.0)));
    a78 = (tri_real)((a2!=TRI_C(0.0))&&(a78!=TRI_C(0.0)));
    a2 = (tri_real)((a2!=TRI_C(0.0))||(a26!=TRI_C(0.0)));
    a78 = (tri_real)((a78!=TRI_C(0.0))&&(a2!=TRI_C(0.0)));
    a23 = (tri_real)((a23!=TRI_C(0.0))||(a26!=TRI_C(0.0)));
    a78 = (tri_real)((a78!=TRI_C(0.0))&&(a23!=TRI_C(0.0)));
    a78 = (tri_real)(!(a78!=TRI_C(0.0)));
    a23 = r->xi_d_dddot[2];
    a7 = a13*a7;
    a23 = a23-a7;
    a9 = a16*a9;
    a23 = a23-a9;
    a9 = fresh;
    a7 = a54-a9;
    a26 = z[0];
    a2 = dt;
    a81 = a2/a1;
    a82 = y->eta[2];
    a83 = TRI_SIN(a82);
    a84 = a72*a83;
    a85 = TRI_COS(a82);
    a86 = a76*a85;
    a87 = a86*a70;
    a87 = a84+a87;
    a88 = thrust_prev;
    a89 = a87*a88;
    a90 = side_force;
    a91 = a72*a85;
    a92 = a91*a70;
    a93 = a83*a76;
    a92 = a92-a93;
    a92 = a90*a92;
    a89 = a89-a92;
    a89 = a81*a89;
    a89 = a26+a89;
    a89 = a7*a89;
    a89 = a12-a89;
    a93 = a12*a9;
    a89 = a89-a93;
    a94 = gains->observer;
    a95 = a94+a94;
    a96 = a89*a95;
    a96 = a29+a96;
    a87 = a87*a59;
    a87 = a87-a92;
    a87 = a87/a1;
    a96 = a96+a87;
    a96 = a96-a28;
    a14 = a96*a14;
    a23 = a23-a14;
    a11 = a19*a11;
    a23 = a23-a11;
    a11 = z[1];
    a14 = a83*a70;
    a14 = a14*a76;
    a14 = a14-a91;
    a91 = a14*a88;
    a28 = a84*a70;
    a28 = a86+a28;
    a28 = a90*a28;
    a91 = a91-a28;
    a91 = a81*a91;
    a91 = a11+a91;
    a91 = a7*a91;
    a91 = a15-a91;
    a87 = a15*a9;
    a91 = a91-a87;
    a92 = a95*a91;
    a92 = a40+a92;
    a14 = a14*a59;
    a14 = a14-a28;
    a14 = a14/a1;
    a92 = a92+a14;
    a92 = a92-a39;
    a17 = a92*a17;
    a23 = a23-a17;
    a17 = z[2];
    a39 = a73/a1;
    a14 = a76*a88;
    a28 = a72*a90;
    a14 = a14-a28;
    a97 = a39*a14;
    a97 = a97-a21;
    a97 = a2*a97;
    a97 = a17+a97;
    a97 = a7*a97;
    a97 = a18-a97;
    a9 = a18*a9;
    a97 = a97-a9;
    a94 = a94*a94;
    a98 = a97*a94;
    a23 = a23-a98;
    a97 = a95*a97;
    a97 = a4+a97;
    a98 = a76*a59;
    a98 = a98-a28;
    a39 = a39*a98;
    a97 = a97+a39;
    a97 = a97-a3;
    a97 = a97-a21;
    a20 = a97*a20;
    a23 = a23-a20;
    a24 = a24/a49;
    a24 = a23*a24;
    a20 = a24*a46;
    a20 = (a78!=TRI_C(0.0)?a20:TRI_C(0.0));
    a20 = (a50!=TRI_C(0.0)?a20:TRI_C(0.0));
    a3 = r->xi_d_dddot[0];
    a31 = a13*a31;
    a3 = a3-a31;
    a32 = a16*a32;
    a3 = a3-a32;
    a89 = a89*a94;
    a3 = a3-a89;
    a34 = a96*a34;
    a3 = a3-a34;
    a33 = a19*a33;
    a3 = a3-a33;
    a35 = a92*a35;
    a3 = a3-a35;
    a36 = a97*a36;
    a3 = a3-a36;
    a36 = a5*a3;
    a35 = r->psi_d_dot;
    a30 = a30+a41;
    a30 = a35*a30;
    a36 = a36+a30;
    a30 = r->xi_d_dddot[1];
    a13 = a13*a42;
    a30 = a30-a13;
    a16 = a16*a6;
    a30 = a30-a16;
    a96 = a96*a10;
    a30 = a30-a96;
    a19 = a19*a8;
    a30 = a30-a19;
    a91 = a91*a94;
    a30 = a30-a91;
    a92 = a92*a43;
    a30 = a30-a92;
    a97 = a97*a44;
    a30 = a30-a97;
    a97 = a38*a30;
    a36 = a36-a97;
    a52 = (a50!=TRI_C(0.0)?a52:TRI_C(0.0));
    a97 = (tri_real)(!(a50!=TRI_C(0.0)));
    a97 = (a97!=TRI_C(0.0)?a54:TRI_C(0.0));
    a52 = a52+a97;
    a49 = a49*a47;
    a25 = a25/a49;
    a49 = a25*a46;
    a47 = a49*a46;
    a47 = -a47;
    a47 = (a50!=TRI_C(0.0)?a47:TRI_C(0.0));
    a47 = a52+a47;
    a47 = a36*a47;
    a20 = a20+a47;
    a25 = a25*a48;
    a38 = a38*a3;
    a5 = a5*a30;
    a38 = a38+a5;
    a45 = a45-a37;
    a45 = a35*a45;
    a38 = a38+a45;
    a45 = a25*a38;
    a45 = a45*a46;
    a45 = -a45;
    a45 = (a50!=TRI_C(0.0)?a45:TRI_C(0.0));
    a20 = a20+a45;
    a24 = a24*a48;
    a24 = (a78!=TRI_C(0.0)?a24:TRI_C(0.0));
    a24 = (a50!=TRI_C(0.0)?a24:TRI_C(0.0));
    a25 = a25*a48;
    a25 = -a25;
    a25 = (a50!=TRI_C(0.0)?a25:TRI_C(0.0));
    a52 = a52+a25;
    a38 = a38*a52;
    a24 = a24+a38;
    a49 = a49*a36;
    a49 = a49*a48;
    a49 = -a49;
    a50 = (a50!=TRI_C(0.0)?a49:TRI_C(0.0));
    a24 = a24+a50;
    a50 = a24*a53;
    a49 = a23*a22;
    a49 = (a78!=TRI_C(0.0)?a49:TRI_C(0.0));
    a50 = a50+a49;
    a50 = a50/a79;
    a50 = a50/a79;
    a50 = a50*a51;
    a20 = a20-a50;
    a20 = a20/a79;
    a55 = a55/a58;
    a55 = a54+a55;
    a20 = a20/a55;
    a75 = a75-a20;
    a55 = gains->k_s[0];
    a55 = a54+a55;
    a55 = a75*a55;
    a58 = first;
    a79 = a55*a58;
    a67 = a67+a79;
    a79 = a67-a55;
    a50 = w[2];
    a74 = a74+a77;
    a77 = gains->alpha[2];
    a51 = a82-a27;
    a49 = TRI_C(6.283185307179586);
    a48 = TRI_C(3.141592653589793);
    a48 = a48+a82;
    a48 = a48-a27;
    a48 = a48/a49;
    a48 = TRI_FLOOR(a48);
    a49 = a49*a48;
    a51 = a51-a49;
    a77 = a77*a51;
    a74 = a74+a77;
    a74 = a74-a35;
    a77 = gains->k_s[2];
    a77 = a54+a77;
    a77 = a74*a77;
    a49 = a77*a58;
    a50 = a50+a49;
    a49 = a50-a77;
    a48 = a70*a49;
    a48 = a79-a48;
    a82 = a76*a61;
    a36 = a72*a62;
    a38 = a82-a36;
    a52 = a72*a61;
    a25 = a76*a62;
    a45 = a52+a25;
    a46 = a38*a45;
    a48 = a48-a46;
    a48 = a66*a48;
    a65 = a65+a48;
    a48 = p->J[1];
    a63 = a63*a48;
    a65 = a65-a63;
    a60 = a60*a65;
    a0 = a0+a60;
    a60 = A_inv[2];
    a62 = a68*a62;
    a63 = a62*a66;
    a46 = w[1];
    a37 = gains->alpha[1];
    a5 = a53/a22;
    a5 = TRI_ATAN(a5);
    a69 = a69-a5;
    a37 = a37*a69;
    a82 = a82+a37;
    a23 = a23/a22;
    a23 = a23*a53;
    a78 = (a78!=TRI_C(0.0)?a23:TRI_C(0.0));
    a24 = a24-a78;
    a24 = a24/a22;
    a56 = a56/a57;
    a56 = a54+a56;
    a24 = a24/a56;
    a82 = a82-a24;
    a82 = a82-a36;
    a36 = gains->k_s[1];
    a54 = a54+a36;
    a54 = a82*a54;
    a58 = a54*a58;
    a46 = a46+a58;
    a58 = a46-a54;
    a36 = a76*a58;
    a45 = a45/a73;
    a56 = a70/a73;
    a52 = a56*a52;
    a52 = a68+a52;
    a56 = a56*a25;
    a52 = a52+a56;
    a56 = a76*a52;
    a56 = a56*a73;
    a25 = a72*a38;
    a57 = a70*a25;
    a56 = a56-a57;
    a56 = a45*a56;
    a36 = a36+a56;
    a56 = a72*a73;
    a56 = a56*a49;
    a36 = a36+a56;
    a25 = a52*a25;
    a36 = a36-a25;
    a36 = a48*a36;
    a63 = a63+a36;
    a62 = a62*a64;
    a63 = a63-a62;
    a60 = a60*a63;
    a0 = a0+a60;
    a60 = A_inv[3];
    a68 = a68*a61;
    a48 = a68*a48;
    a61 = a76*a73;
    a61 = a61*a49;
    a38 = a76*a38;
    a62 = a52*a38;
    a61 = a61-a62;
    a38 = a70*a38;
    a52 = a52*a72;
    a52 = a52*a73;
    a38 = a38+a52;
    a45 = a45*a38;
    a61 = a61-a45;
    a45 = a72*a58;
    a61 = a61-a45;
    a64 = a64*a61;
    a48 = a48+a64;
    a68 = a68*a66;
    a48 = a48-a68;
    a60 = a60*a48;
    a0 = a0+a60;
    cmd->f[0] = a0;
    probe = a0;
    a0 = A_inv[4];
    a0 = a0*a59;
    a60 = A_inv[5];
    a60 = a60*a65;
    a0 = a0+a60;
    a60 = A_inv[6];
    a60 = a60*a63;
    a0 = a0+a60;
    a60 = A_inv[7];
    a60 = a60*a48;
    a0 = a0+a60;
    cmd->f[1] = a0;
    probe += a0;
    a0 = A_inv[10];
    a0 = a0*a63;
    a60 = A_inv[11];
    a60 = a60*a48;
    a0 = a0+a60;
    a60 = A_inv[8];
    a60 = a60*a59;
    a0 = a0+a60;
    a60 = a0*a0;
    a68 = A_inv[12];
    a68 = a68*a59;
    a66 = A_inv[14];
    a66 = a66*a63;
    a68 = a68+a66;
    a66 = A_inv[15];
    a66 = a66*a48;
    a68 = a68+a66;
    a66 = a68*a68;
    a60 = a60+a66;
    a60 = TRI_SQRT(a60);
    cmd->f[2] = a60;
    probe += a60;
    a60 = a68/a0;
    a60 = TRI_ATAN(a60);
    cmd->delta = a60;
    probe += a60;
    cmd->T = a59;
    cmd->tau[0] = a65;
    cmd->tau[1] = a63;
    cmd->tau[2] = a48;
    cmd->eta_d[0] = a80;
    cmd->eta_d[1] = a5;
    cmd->eta_d[2] = a27;
    cmd->eta_d_dot[0] = a20;
    cmd->eta_d_dot[1] = a24;
    cmd->eta_d_dot[2] = a35;
    cmd->e[0] = a71;
    cmd->e[1] = a69;
    cmd->e[2] = a51;
    cmd->s[0] = a75;
    cmd->s[1] = a82;
    cmd->s[2] = a74;
    cmd->u[0] = a79;
    cmd->u[1] = a58;
    cmd->u[2] = a49;
    cmd->d_hat[0] = a29;
    cmd->d_hat[1] = a40;
    cmd->d_hat[2] = a4;
    next->tail_a = a0;
    next->side_force = a68;
    next->w_now[0] = a67;
    next->w_now[1] = a46;
    next->w_now[2] = a50;
    a68 = gains->beta[0];
    a55 = a55*a68;
    a68 = gains->h[0];
    a75 = (a75>TRI_C(0.0)?TRI_C(1.0):(a75<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a68 = a68*a75;
    a55 = a55+a68;
    a55 = a2*a55;
    a67 = a67-a55;
    next->w_next[0] = a67;
    probe += a67;
    a67 = gains->beta[1];
    a54 = a54*a67;
    a67 = gains->h[1];
    a82 = (a82>TRI_C(0.0)?TRI_C(1.0):(a82<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a67 = a67*a82;
    a54 = a54+a67;
    a54 = a2*a54;
    a46 = a46-a54;
    next->w_next[1] = a46;
    probe += a46;
    a46 = gains->beta[2];
    a77 = a77*a46;
    a46 = gains->h[2];
    a74 = (a74>TRI_C(0.0)?TRI_C(1.0):(a74<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a46 = a46*a74;
    a77 = a77+a46;
    a77 = a2*a77;
    a50 = a50-a77;
    next->w_next[2] = a50;
    probe += a50;
    next->lift = a22;
    a22 = a70*a86;
    a22 = a84+a22;
    a22 = a88*a22;
    a85 = a85*a72;
    a72 = a70*a85;
    a50 = a76*a83;
    a72 = a72-a50;
    a72 = a90*a72;
    a22 = a22-a72;
    a22 = a81*a22;
    a26 = a26+a22;
    a26 = a7*a26;
    a26 = a26+a93;
    a12 = a12-a26;
    a93 = a12*a95;
    a93 = a29+a93;
    a93 = a2*a93;
    a26 = a26+a93;
    next->z_next[0] = a26;
    probe += a26;
    a76 = a70*a76;
    a76 = a76*a83;
    a76 = a76-a85;
    a88 = a88*a76;
    a70 = a70*a84;
    a86 = a86+a70;
    a90 = a90*a86;
    a88 = a88-a90;
    a81 = a81*a88;
    a11 = a11+a81;
    a11 = a7*a11;
    a11 = a11+a87;
    a15 = a15-a11;
    a87 = a95*a15;
    a87 = a40+a87;
    a87 = a2*a87;
    a11 = a11+a87;
    next->z_next[1] = a11;
    probe += a11;
    a14 = a14/a1;
    a14 = a14*a73;
    a14 = a14-a21;
    a14 = a2*a14;
    a17 = a17+a14;
    a7 = a7*a17;
    a7 = a7+a9;
    a18 = a18-a7;
    a95 = a95*a18;
    a95 = a4+a95;
    a95 = a2*a95;
    a7 = a7+a95;
    next->z_next[2] = a7;
    probe += a7;
    a2 = a2*a94;
    a12 = a12*a2;
    a29 = a29+a12;
    next->d_next[0] = a29;
    probe += a29;
    a15 = a15*a2;
    a40 = a40+a15;
    next->d_next[1] = a40;
    probe += a40;
    a18 = a18*a2;
    a4 = a4+a18;
    next->d_next[2] = a4;
    probe += a4;
  }
  if (!(probe - probe == TRI_C(0.0))) return TRI_ERR_NUMERIC;
  return TRI_OK;
}

int tri_controller_update(const tri_params *p, const tri_gains *gains, const tri_measurement *y, const tri_reference *r, const tri_real A_inv[16], const tri_real limits[3], tri_real side_force, tri_real thrust_prev, const tri_real w[3], const tri_real z[3], const tri_real d[3], tri_real first, tri_real fresh, tri_real dt, tri_command *cmd, tri_update *next) {
  if (!p || !gains || !y || !r || !A_inv || !limits || !w || !z || !d || !cmd || !next) return TRI_ERR_NULL;
  return tri_controller_update_body(p, gains, y, r, A_inv, limits, side_force, thrust_prev, w, z, d, first, fresh, dt, cmd, next);
}

/* Disarm *c: every step returns status and holds f = 0, delta = 0. */
static int tri_disarm(tri_controller *c, int status) {
  int i;
  c->status = status;
  c->started = 0;
  c->side_force = c->thrust_last = TRI_C(0.0);
  c->delta_last = TRI_C(0.0);
  for (i = 0; i < 3; ++i) c->w[i] = c->z[i] = c->d[i] = c->q[i] = c->f_last[i] = TRI_C(0.0);
  c->y_f.xi[0] = TRI_C(0.0);
  c->y_f.xi[1] = TRI_C(0.0);
  c->y_f.xi[2] = TRI_C(0.0);
  c->y_f.xi_dot[0] = TRI_C(0.0);
  c->y_f.xi_dot[1] = TRI_C(0.0);
  c->y_f.xi_dot[2] = TRI_C(0.0);
  c->y_f.eta[0] = TRI_C(0.0);
  c->y_f.eta[1] = TRI_C(0.0);
  c->y_f.eta[2] = TRI_C(0.0);
  c->y_f.omega_body[0] = TRI_C(0.0);
  c->y_f.omega_body[1] = TRI_C(0.0);
  c->y_f.omega_body[2] = TRI_C(0.0);
  return status;
}

/* The first field of *p out of range (documented at tri_controller_init), or TRI_OK. */
static int tri_check_params(const tri_params *p) {
  int i;
  if (!(p->m >= TRI_C(1e-15) && p->m <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->g >= TRI_C(1e-15) && p->g <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  for (i = 0; i < 3; ++i) if (!(p->J[i] >= TRI_C(1e-15) && p->J[i] <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->l >= TRI_C(1e-15) && p->l <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->l3 >= TRI_C(1e-15) && p->l3 <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->alpha >= TRI_C(1e-15) && p->alpha < TRI_C(1.5707963267948966))) return TRI_ERR_PARAMS;
  if (!(p->k >= TRI_C(1e-15) && p->k <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->f_min == TRI_C(0.0) || (p->f_min >= TRI_C(1e-15) && p->f_min <= TRI_C(1000000000000000.0)))) return TRI_ERR_PARAMS;
  if (!(p->f_max == TRI_C(0.0) || (p->f_max >= TRI_C(1e-15) && p->f_max <= TRI_C(1000000000000000.0)))) return TRI_ERR_PARAMS;
  if (!(p->delta_max >= TRI_C(1e-15) && p->delta_max < TRI_C(1.5707963267948966))) return TRI_ERR_PARAMS;
  if (!(p->delta_rate_max >= TRI_C(1e-15) && p->delta_rate_max <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->J[0] <= p->J[1] + p->J[2] && p->J[1] <= p->J[0] + p->J[2] && p->J[2] <= p->J[0] + p->J[1])) return TRI_ERR_PARAMS;
  if (!(p->f_max > p->f_min)) return TRI_ERR_PARAMS;
  if (!(p->k * TRI_SIN(p->delta_max) < p->l3 * TRI_COS(p->delta_max))) return TRI_ERR_PARAMS;
  return TRI_OK;
}

/* The first field of *g out of range (documented at tri_controller_init), or TRI_OK. */
static int tri_check_gains(const tri_gains *g) {
  int i;
  for (i = 0; i < 18; ++i) if (!(isfinite(g->K_xi[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->alpha[i] > TRI_C(0.0) && isfinite(g->alpha[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->beta[i] > TRI_C(0.0) && isfinite(g->beta[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->k_s[i] > TRI_C(0.0) && isfinite(g->k_s[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->h[i] >= TRI_C(0.0) && isfinite(g->h[i]))) return TRI_ERR_GAINS;
  if (!(isfinite(g->envelope))) return TRI_ERR_GAINS;
  if (!(isfinite(g->tilt_max))) return TRI_ERR_GAINS;
  for (i = 0; i < 2; ++i) if (!(isfinite(g->thrust_range[i]))) return TRI_ERR_GAINS;
  if (!(isfinite(g->observer))) return TRI_ERR_GAINS;
  for (i = 0; i < 4; ++i) if (!(isfinite(g->filter_hz[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 2; ++i) if (!(isfinite(g->motor_lead[i]))) return TRI_ERR_GAINS;
  if (!(g->envelope == TRI_C(0.0) || g->envelope == TRI_C(1.0))) return TRI_ERR_GAINS;
  if (!(g->tilt_max > TRI_C(0.0) && g->tilt_max < TRI_C(1.5707963267948966))) return TRI_ERR_GAINS;
  if (!(g->thrust_range[0] > TRI_C(0.0) && g->thrust_range[1] <= TRI_C(1.0) && g->thrust_range[0] < g->thrust_range[1] * TRI_COS(g->tilt_max))) return TRI_ERR_GAINS;
  if (!(g->observer >= TRI_C(0.0) && g->observer <= TRI_C(1000.0))) return TRI_ERR_GAINS;
  if (!(g->filter_hz[0] >= TRI_C(0.0) && g->filter_hz[0] <= TRI_C(10000.0) && g->filter_hz[1] >= TRI_C(0.0) && g->filter_hz[1] <= TRI_C(10000.0) && g->filter_hz[2] >= TRI_C(0.0) && g->filter_hz[2] <= TRI_C(10000.0) && g->filter_hz[3] >= TRI_C(0.0) && g->filter_hz[3] <= TRI_C(10000.0))) return TRI_ERR_GAINS;
  if (!(g->motor_lead[0] >= TRI_C(0.0) && g->motor_lead[0] <= TRI_C(1.0) && g->motor_lead[1] >= TRI_C(0.0001) && g->motor_lead[1] <= TRI_C(1.0))) return TRI_ERR_GAINS;
  return TRI_OK;
}

int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law) {
  int i, status;
  if (!c || !p || !g) return TRI_ERR_NULL;
  if (law != TRI_LAW_RISE && law != TRI_LAW_PD && law != TRI_LAW_PAPER) return tri_disarm(c, TRI_ERR_ARG);
  status = tri_check_params(p);
  if (status == TRI_OK) status = tri_check_gains(g);
  if (status != TRI_OK) return tri_disarm(c, status);
  (void)tri_disarm(c, TRI_OK);
  c->params = *p;
  c->gains = *g;
  if (law == TRI_LAW_PAPER) {
    c->gains.envelope = TRI_C(0.0);
    c->gains.observer = TRI_C(0.0);
    c->gains.filter_hz[0] = TRI_C(0.0);
    c->gains.filter_hz[1] = TRI_C(0.0);
    c->gains.filter_hz[2] = TRI_C(0.0);
    c->gains.filter_hz[3] = TRI_C(0.0);
    c->gains.motor_lead[0] = TRI_C(0.0);
  }
  c->law = law;
  for (i = 0; i < 3; ++i) c->f_last[i] = p->f_min;
  (void)tri_allocation_inverse_body(p, c->A_inv);
  (void)tri_envelope_limits_body(p, &c->gains, c->limits);
  return TRI_OK;
}

/* Whether the exact inverse (f, delta, tail_a = f3 cos(delta)) is within every limit, the servo
 * within [lo, hi]; then it is the command.  Inline, so that an unsaturated step pays a few compares
 * and no call. */
static int tri_within_limits(const tri_params *p, tri_real lo, tri_real hi, tri_real tail_a, const tri_real f[3],
                             tri_real delta) {
  return tail_a > TRI_C(0.0) && delta >= lo && delta <= hi && f[0] >= p->f_min && f[0] <= p->f_max &&
         f[1] >= p->f_min && f[1] <= p->f_max && f[2] >= p->f_min && f[2] <= p->f_max;
}

/* The saturating allocation (documented at tri_controller_step) of an exact inverse that is not
 * tri_within_limits, for servo angles in [lo, hi].  In: f and *delta of the exact inverse, tail_a =
 * f3 cos(delta) and *side_force = f3 sin(delta) of it.  Out: the command and its side force.
 * Returns the TRI_SAT_* bits. */
static int tri_saturate(const tri_params *p, tri_real lo, tri_real hi, tri_real T, const tri_real tau[3],
                        tri_real tail_a, tri_real f[3], tri_real *delta, tri_real *side_force) {
  tri_real d = *delta, F[9], dir[3], rp[3], lambda = TRI_C(1.0), t_lo, t_hi, t = T;
  int i, j, flags = TRI_SAT_YAW;
  /* a3 <= 0: the tail would have to push down; tilt as far as allowed towards the side force. */
  if (!(tail_a > TRI_C(0.0))) d = *side_force >= TRI_C(0.0) ? hi : lo;
  if (d < lo) d = lo;
  if (d > hi) d = hi;
  if (d != *delta) flags |= TRI_SAT_SERVO;
  (void)tri_allocation_fixed_servo_body(p, d, F);
  for (i = 0; i < 3; ++i) {
    dir[i] = F[3 * i];
    rp[i] = F[3 * i + 1] * tau[0] + F[3 * i + 2] * tau[1];
  }
  /* Largest lambda with max_i (f_min - lambda rp_i) / dir_i <= min_j (f_max - lambda rp_j) / dir_j. */
  for (i = 0; i < 3; ++i) {
    for (j = 0; j < 3; ++j) {
      const tri_real slope = rp[j] / dir[j] - rp[i] / dir[i], room = p->f_max / dir[j] - p->f_min / dir[i];
      if (slope * lambda > room) lambda = room > TRI_C(0.0) ? room / slope : TRI_C(0.0);
    }
  }
  if (lambda < TRI_C(1.0)) flags |= TRI_SAT_ROLL_PITCH;
  t_lo = (p->f_min - lambda * rp[0]) / dir[0];
  t_hi = (p->f_max - lambda * rp[0]) / dir[0];
  for (i = 1; i < 3; ++i) {
    const tri_real a = (p->f_min - lambda * rp[i]) / dir[i], b = (p->f_max - lambda * rp[i]) / dir[i];
    if (a > t_lo) t_lo = a;
    if (b < t_hi) t_hi = b;
  }
  if (t < t_lo) t = t_lo;
  if (t > t_hi) t = t_hi;
  if (t != T) flags |= TRI_SAT_THRUST;
  /* Moving the thrust or scaling roll-pitch is what puts a motor on a limit. */
  if (flags & (TRI_SAT_THRUST | TRI_SAT_ROLL_PITCH)) flags |= TRI_SAT_MOTOR;
  for (i = 0; i < 3; ++i) {
    f[i] = dir[i] * t + lambda * rp[i];
    if (f[i] < p->f_min) f[i] = p->f_min; /* rounding, or a thrust range no direction fits */
    if (f[i] > p->f_max) f[i] = p->f_max;
  }
  *delta = d;
  *side_force = f[2] * TRI_SIN(d);
  return flags;
}

int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation) {
  tri_real side_force, tail_a;
  int status;
  if (!p || !wrench || !f || !delta || !saturation) return TRI_ERR_NULL;
  status = tri_check_params(p);
  if (status != TRI_OK) return status;
  if (!((TRI_C(0.0) * wrench[0] + TRI_C(0.0) * wrench[1] + TRI_C(0.0) * wrench[2] + TRI_C(0.0) * wrench[3] == TRI_C(0.0)) && delta_lo <= delta_hi)) return TRI_ERR_ARG;
  if (delta_lo < -p->delta_max) delta_lo = -p->delta_max;
  if (delta_hi > p->delta_max) delta_hi = p->delta_max;
  if (delta_lo > delta_hi) return TRI_ERR_ARG;
  if (tri_wrench_inverse_body(p, wrench, f, delta) != TRI_OK) return TRI_ERR_NUMERIC;
  side_force = f[2] * TRI_SIN(*delta);
  tail_a = f[2] * TRI_COS(*delta);
  *saturation = tri_within_limits(p, delta_lo, delta_hi, tail_a, f, *delta)
                    ? 0
                    : tri_saturate(p, delta_lo, delta_hi, wrench[0], wrench + 1, tail_a, f, delta, &side_force);
  if (!(TRI_C(0.0) * f[0] + TRI_C(0.0) * f[1] + TRI_C(0.0) * f[2] + TRI_C(0.0) * *delta == TRI_C(0.0))) return TRI_ERR_NUMERIC;
  return TRI_OK;
}

/* Why a step whose results are not all finite failed: a NaN or Inf in its inputs, or an overflow. */
static int tri_nonfinite_cause(const tri_measurement *y, const tri_reference *r) {
  if (!(TRI_C(0.0) * y->xi[0] + TRI_C(0.0) * y->xi[1] + TRI_C(0.0) * y->xi[2] + TRI_C(0.0) * y->xi_dot[0] + TRI_C(0.0) * y->xi_dot[1] + TRI_C(0.0) * y->xi_dot[2] + TRI_C(0.0) * y->eta[0] + TRI_C(0.0) * y->eta[1] + TRI_C(0.0) * y->eta[2] + TRI_C(0.0) * y->omega_body[0] + TRI_C(0.0) * y->omega_body[1] + TRI_C(0.0) * y->omega_body[2] == TRI_C(0.0))) return TRI_ERR_MEASUREMENT;
  if (!(TRI_C(0.0) * r->xi_d[0] + TRI_C(0.0) * r->xi_d[1] + TRI_C(0.0) * r->xi_d[2] + TRI_C(0.0) * r->xi_d_dot[0] + TRI_C(0.0) * r->xi_d_dot[1] + TRI_C(0.0) * r->xi_d_dot[2] + TRI_C(0.0) * r->xi_d_ddot[0] + TRI_C(0.0) * r->xi_d_ddot[1] + TRI_C(0.0) * r->xi_d_ddot[2] + TRI_C(0.0) * r->xi_d_dddot[0] + TRI_C(0.0) * r->xi_d_dddot[1] + TRI_C(0.0) * r->xi_d_dddot[2] + TRI_C(0.0) * r->psi_d + TRI_C(0.0) * r->psi_d_dot == TRI_C(0.0))) return TRI_ERR_REFERENCE;
  return TRI_ERR_NUMERIC;
}

/* A failed step: hold the last good actuator command, zero the rest. */
static int tri_hold(const tri_controller *c, tri_command *cmd, int status) {
  int i;
  cmd->f[0] = TRI_C(0.0);
  cmd->f[1] = TRI_C(0.0);
  cmd->f[2] = TRI_C(0.0);
  cmd->delta = TRI_C(0.0);
  cmd->T = TRI_C(0.0);
  cmd->tau[0] = TRI_C(0.0);
  cmd->tau[1] = TRI_C(0.0);
  cmd->tau[2] = TRI_C(0.0);
  cmd->eta_d[0] = TRI_C(0.0);
  cmd->eta_d[1] = TRI_C(0.0);
  cmd->eta_d[2] = TRI_C(0.0);
  cmd->eta_d_dot[0] = TRI_C(0.0);
  cmd->eta_d_dot[1] = TRI_C(0.0);
  cmd->eta_d_dot[2] = TRI_C(0.0);
  cmd->e[0] = TRI_C(0.0);
  cmd->e[1] = TRI_C(0.0);
  cmd->e[2] = TRI_C(0.0);
  cmd->s[0] = TRI_C(0.0);
  cmd->s[1] = TRI_C(0.0);
  cmd->s[2] = TRI_C(0.0);
  cmd->u[0] = TRI_C(0.0);
  cmd->u[1] = TRI_C(0.0);
  cmd->u[2] = TRI_C(0.0);
  cmd->d_hat[0] = TRI_C(0.0);
  cmd->d_hat[1] = TRI_C(0.0);
  cmd->d_hat[2] = TRI_C(0.0);
  for (i = 0; i < 3; ++i) cmd->f[i] = c->f_last[i];
  cmd->delta = c->delta_last;
  cmd->saturation = 0;
  cmd->status = status;
  return status;
}

/* The measurement the step uses: each field low-passed from the last good step's by backward Euler,
 * x_f += k (x - x_f) with k = w dt / (1 + w dt), w = 2 pi filter_hz of the field (stable at any
 * cutoff), the yaw through its difference wrapped to [-pi, pi); a cutoff of 0, or the first step,
 * passes y through. */
static void tri_filter(const tri_controller *c, const tri_measurement *y, tri_real dt, tri_measurement *out) {
  const tri_real two_pi_dt = TRI_C(6.283185307179586) * dt;
  tri_real k, step;
  if (!c->started) {
    *out = *y;
    return;
  }
  if (c->gains.filter_hz[0] != TRI_C(0.0)) {
    k = c->gains.filter_hz[0] * two_pi_dt;
    k = k / (TRI_C(1.0) + k);
    step = y->xi[0] - c->y_f.xi[0];
    out->xi[0] = c->y_f.xi[0] + k * step;
    step = y->xi[1] - c->y_f.xi[1];
    out->xi[1] = c->y_f.xi[1] + k * step;
    step = y->xi[2] - c->y_f.xi[2];
    out->xi[2] = c->y_f.xi[2] + k * step;
  } else {
    out->xi[0] = y->xi[0];
    out->xi[1] = y->xi[1];
    out->xi[2] = y->xi[2];
  }
  if (c->gains.filter_hz[1] != TRI_C(0.0)) {
    k = c->gains.filter_hz[1] * two_pi_dt;
    k = k / (TRI_C(1.0) + k);
    step = y->xi_dot[0] - c->y_f.xi_dot[0];
    out->xi_dot[0] = c->y_f.xi_dot[0] + k * step;
    step = y->xi_dot[1] - c->y_f.xi_dot[1];
    out->xi_dot[1] = c->y_f.xi_dot[1] + k * step;
    step = y->xi_dot[2] - c->y_f.xi_dot[2];
    out->xi_dot[2] = c->y_f.xi_dot[2] + k * step;
  } else {
    out->xi_dot[0] = y->xi_dot[0];
    out->xi_dot[1] = y->xi_dot[1];
    out->xi_dot[2] = y->xi_dot[2];
  }
  if (c->gains.filter_hz[2] != TRI_C(0.0)) {
    k = c->gains.filter_hz[2] * two_pi_dt;
    k = k / (TRI_C(1.0) + k);
    step = y->eta[0] - c->y_f.eta[0];
    out->eta[0] = c->y_f.eta[0] + k * step;
    step = y->eta[1] - c->y_f.eta[1];
    out->eta[1] = c->y_f.eta[1] + k * step;
    step = y->eta[2] - c->y_f.eta[2];
    if (step >= TRI_C(3.141592653589793) || step < -TRI_C(3.141592653589793)) /* the floor only off [-pi, pi) */
      step -= TRI_C(6.283185307179586) * TRI_FLOOR((step + TRI_C(3.141592653589793)) / TRI_C(6.283185307179586));
    out->eta[2] = c->y_f.eta[2] + k * step;
  } else {
    out->eta[0] = y->eta[0];
    out->eta[1] = y->eta[1];
    out->eta[2] = y->eta[2];
  }
  if (c->gains.filter_hz[3] != TRI_C(0.0)) {
    k = c->gains.filter_hz[3] * two_pi_dt;
    k = k / (TRI_C(1.0) + k);
    step = y->omega_body[0] - c->y_f.omega_body[0];
    out->omega_body[0] = c->y_f.omega_body[0] + k * step;
    step = y->omega_body[1] - c->y_f.omega_body[1];
    out->omega_body[1] = c->y_f.omega_body[1] + k * step;
    step = y->omega_body[2] - c->y_f.omega_body[2];
    out->omega_body[2] = c->y_f.omega_body[2] + k * step;
  } else {
    out->omega_body[0] = y->omega_body[0];
    out->omega_body[1] = y->omega_body[1];
    out->omega_body[2] = y->omega_body[2];
  }
}

/* The motor lead (motor_lead = (tau_m, tau_f), tau_m > 0): each command f led by
 * (tau_m s + 1) / (tau_f s + 1) = tau_m / tau_f + (1 - tau_m / tau_f) / (tau_f s + 1), by backward
 * Euler: q += dt / (tau_f + dt) (f - q), f = q + tau_m / tau_f (f - q), clipped to [f_min, f_max].
 * A first-order motor of time constant tau_m then answers as one of tau_f. */
static void tri_lead(tri_controller *c, tri_real dt, tri_real f[3]) {
  const tri_real b = dt / (c->gains.motor_lead[1] + dt), gain = c->gains.motor_lead[0] / c->gains.motor_lead[1];
  int i;
  for (i = 0; i < 3; ++i) {
    c->q[i] = c->started ? c->q[i] + b * (f[i] - c->q[i]) : f[i];
    f[i] = c->q[i] + gain * (f[i] - c->q[i]);
    if (f[i] < c->params.f_min) f[i] = c->params.f_min;
    if (f[i] > c->params.f_max) f[i] = c->params.f_max;
  }
}

int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd) {
  tri_update upd;
  tri_measurement y_f;
  int i;
  if (!c || !y || !r || !cmd) return TRI_ERR_NULL;
  if (c->status != TRI_OK) return tri_hold(c, cmd, c->status);
  if (!(dt > TRI_C(0.0) && dt <= (tri_real)TRI_DT_MAX)) return tri_hold(c, cmd, TRI_ERR_DT);
  tri_filter(c, y, dt, &y_f);
  {
    /* RISE starts bumpless: its first step, from the w = 0 of init, sets w = (k_s + 1) s, so u(0) = 0;
       PD keeps w = 0.
       The update tests its results for NaN and Inf (a sum of them beyond the range, of results
       near 1e306, counts as an overflow); only when one is not finite are the inputs searched
       for the cause. */
    const int finite =
        tri_controller_update_body(&c->params, &c->gains, &y_f, r, c->A_inv, c->limits, c->side_force, c->thrust_last,
                                   c->w, c->z, c->d, (c->law != TRI_LAW_PD && !c->started) ? TRI_C(1.0) : TRI_C(0.0),
                                   c->started ? TRI_C(0.0) : TRI_C(1.0), dt, cmd, &upd) == TRI_OK;
    const int cause = finite ? TRI_OK : tri_nonfinite_cause(y, r);
    if (cause == TRI_ERR_MEASUREMENT || cause == TRI_ERR_REFERENCE) return tri_hold(c, cmd, cause);
    if (!(y->eta[1] < TRI_PITCH_LIMIT && y->eta[1] > -TRI_PITCH_LIMIT)) return tri_hold(c, cmd, TRI_ERR_ATTITUDE);
    if (!(upd.lift > TRI_C(0.0))) return tri_hold(c, cmd, TRI_ERR_THRUST);
    if (!finite) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
  }
  {
    /* the servo's travel, and from the second step its slew from the last command */
    const tri_real slew = c->params.delta_rate_max * dt;
    tri_real lo = -c->params.delta_max, hi = c->params.delta_max;
    if (c->started && c->delta_last - slew > lo) lo = c->delta_last - slew;
    if (c->started && c->delta_last + slew < hi) hi = c->delta_last + slew;
    if (tri_within_limits(&c->params, lo, hi, upd.tail_a, cmd->f, cmd->delta)) {
      cmd->saturation = 0;
      c->thrust_last = cmd->T;
    } else {
      cmd->saturation = tri_saturate(&c->params, lo, hi, cmd->T, cmd->tau, upd.tail_a, cmd->f, &cmd->delta,
                                     &upd.side_force);
      /* the re-solve at a clamped servo angle divides by the geometry: with degenerate parameters
         (l sin(alpha) underflowing, found by the fuzzer) it can overflow, and such a command is
         never returned */
      if (!(TRI_C(0.0) * (cmd->f[0] + cmd->f[1] + cmd->f[2] + cmd->delta + upd.side_force) == TRI_C(0.0)))
        return tri_hold(c, cmd, TRI_ERR_NUMERIC);
      c->thrust_last = cmd->f[0] + cmd->f[1] + cmd->f[2] * TRI_COS(cmd->delta);
    }
  }
  if (c->law != TRI_LAW_PD) {
    const int roll_pitch = cmd->saturation & TRI_SAT_ROLL_PITCH, yaw = cmd->saturation & TRI_SAT_YAW;
    c->w[0] = roll_pitch ? upd.w_now[0] : upd.w_next[0];
    c->w[1] = roll_pitch ? upd.w_now[1] : upd.w_next[1];
    c->w[2] = yaw ? upd.w_now[2] : upd.w_next[2];
  }
  /* the observer's model (thrust_last) is the allocated thrust, which the lead makes the motors deliver */
  if (c->gains.motor_lead[0] > TRI_C(0.0)) tri_lead(c, dt, cmd->f);
  for (i = 0; i < 3; ++i) {
    c->f_last[i] = cmd->f[i];
    c->z[i] = upd.z_next[i];
    c->d[i] = upd.d_next[i];
  }
  c->y_f = y_f;
  c->delta_last = cmd->delta;
  c->side_force = upd.side_force;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
