/*
 * tricopter.c: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0.
 * Input hash: sha256:8a7bd4e6a180a090d3d48921980112a410f24112293af6372f45379635ddc9cb
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 * SPDX-License-Identifier: MIT (the generated code may be embedded in any firmware)
 */
#include "tricopter.h"

#include <float.h>
#include <math.h>

/* Every NaN and Inf test below is IEEE-754 arithmetic (0 x == 0, x - x == 0), which
   -ffinite-math-only (also part of -ffast-math and -Ofast) lets the compiler fold to "true": a NaN
   measurement would then return TRI_OK with f = 0.  Such a build is refused rather than disarmed;
   the other fast-math flags are harmless, so add -fno-finite-math-only after them for this file
   (generated/CMakeLists.txt does). */
#if defined(__clang__)
/* clang's -fassociative-math with -fno-signed-zeros (in -ffast-math, with no macro to tell) folds
   0 x == 0 too: this file keeps IEEE semantics whatever the flags */
#pragma float_control(precise, on)
#endif
#if defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__
#if defined(__FAST_MATH__)
#error "tricopter.c: -ffast-math (or -Ofast) implies -ffinite-math-only, which removes the NaN/Inf checks of tri_controller_step: add -fno-finite-math-only after it for this file"
#else
#error "tricopter.c: -ffinite-math-only removes the NaN/Inf checks of tri_controller_step: compile this file without it (or add -fno-finite-math-only)"
#endif
#endif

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
#define TRI_EXPM1 expm1f
#define TRI_LOG logf
#define TRI_POW powf
#define TRI_FABS fabsf
#define TRI_FMIN fminf
#define TRI_FMAX fmaxf
#define TRI_FLOOR floorf
#define TRI_CEIL ceilf
#define TRI_TANH tanhf
#define TRI_EPS FLT_EPSILON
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
#define TRI_EXPM1 expm1
#define TRI_LOG log
#define TRI_POW pow
#define TRI_FABS fabs
#define TRI_FMIN fmin
#define TRI_FMAX fmax
#define TRI_FLOOR floor
#define TRI_CEIL ceil
#define TRI_TANH tanh
#define TRI_EPS DBL_EPSILON
#endif
#define TRI_INF ((tri_real)HUGE_VAL)
#define TRI_ALLOC_TOL (TRI_C(64.0) * TRI_EPS) /* airframes.tricopter.tables.ALLOCATION_ROUNDING */
/* Out of line: the allocation's rare last resort, whose registers would otherwise be saved on its
   common paths too. */
#if defined(__GNUC__)
#define TRI_NOINLINE __attribute__((noinline))
#else
#define TRI_NOINLINE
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
  g->alpha_eta[0] = TRI_C(5.0);
  g->alpha_eta[1] = TRI_C(5.0);
  g->alpha_eta[2] = TRI_C(5.0);
  g->beta_eta[0] = TRI_C(2.0);
  g->beta_eta[1] = TRI_C(2.0);
  g->beta_eta[2] = TRI_C(2.0);
  g->k_s[0] = TRI_C(19.0);
  g->k_s[1] = TRI_C(19.0);
  g->k_s[2] = TRI_C(19.0);
  g->h_eta[0] = TRI_C(25.0);
  g->h_eta[1] = TRI_C(3.5);
  g->h_eta[2] = TRI_C(2.5);
  g->envelope = TRI_C(1.0);
  g->tilt_max = TRI_C(0.6981317007977318);
  g->thrust_range[0] = TRI_C(0.15);
  g->thrust_range[1] = TRI_C(0.9);
  g->observer = TRI_C(4.0);
  g->innovation_limit[0] = TRI_C(1.0);
  g->innovation_limit[1] = TRI_C(2.0);
  g->filter_hz[0] = TRI_C(0.0);
  g->filter_hz[1] = TRI_C(0.0);
  g->filter_hz[2] = TRI_C(30.0);
  g->filter_hz[3] = TRI_C(15.0);
  g->motor_lead[0] = TRI_C(0.03);
  g->motor_lead[1] = TRI_C(0.005);
  g->servo_lag = TRI_C(0.0);
  g->tail_side_force = TRI_C(1.0);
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
  tri_real probe; /* the sum of the results the others reach and of the inputs no result reaches
                     (codegen/nonfinite.py): finite if they all are */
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

/* Eq. (3), linear part: the matrix A with (T, tau) = A (f1, f2, f3 cos(delta), f3 sin(delta)); tri_controller_init computes it once for the saturating allocation.  CasADi: 29 instructions, 7 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_allocation_matrix_body(const tri_params *p, tri_real A[16]) {
  {
    tri_real a0, a1, a2, a3;
    a0 = TRI_C(1.0);
    A[0] = a0;
    A[1] = a0;
    A[2] = a0;
    a0 = TRI_C(0.0);
    A[3] = a0;
    a1 = p->l;
    a2 = p->alpha;
    a3 = TRI_COS(a2);
    a3 = a1*a3;
    A[4] = a3;
    a3 = -a3;
    A[5] = a3;
    A[6] = a0;
    A[7] = a0;
    a2 = TRI_SIN(a2);
    a1 = a1*a2;
    a1 = -a1;
    A[8] = a1;
    A[9] = a1;
    a1 = p->l3;
    A[10] = a1;
    a2 = p->k;
    a0 = -a2;
    A[11] = a0;
    A[12] = a0;
    A[13] = a0;
    A[14] = a2;
    A[15] = a1;
  }
  return TRI_OK;
}

int tri_allocation_matrix(const tri_params *p, tri_real A[16]) {
  if (!p || !A) return TRI_ERR_NULL;
  return tri_allocation_matrix_body(p, A);
}

/* Eq. (3) in the variables (u, v, a3, b3) of the saturating allocation: what the saturating allocation needs of the parameters alone (tri_controller.alloc, TRI_ALLOC_*); tri_controller_init computes it once.  CasADi: 43 instructions, 24 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_allocation_constants_body(const tri_params *p, const tri_real A[16], tri_real consts[11]) {
  {
    tri_real a0, a1, a2, a3, a4, a5;
    a0 = p->delta_max;
    a1 = TRI_COS(a0);
    consts[0] = a1;
    a0 = TRI_SIN(a0);
    consts[1] = a0;
    a0 = A[11];
    a1 = a0*a0;
    a2 = A[10];
    a3 = a2*a2;
    a3 = a1+a3;
    a3 = TRI_SQRT(a3);
    consts[2] = a3;
    a4 = TRI_ATAN2(a0,a2);
    consts[3] = a4;
    a4 = p->f_max;
    a3 = a4/a3;
    a5 = a3*a2;
    consts[4] = a5;
    a3 = a3*a0;
    consts[5] = a3;
    a3 = A[8];
    a2 = a2-a3;
    a3 = a2*a2;
    a1 = a1+a3;
    a1 = TRI_SQRT(a1);
    a4 = a4/a1;
    a1 = a2*a4;
    a1 = -a1;
    consts[6] = a1;
    a4 = a4*a0;
    a4 = -a4;
    consts[7] = a4;
    consts[8] = a2;
    a0 = a0/a2;
    a2 = -a0;
    consts[9] = a2;
    a2 = A[15];
    a4 = A[14];
    a1 = A[12];
    a4 = a4-a1;
    a0 = a0*a4;
    a2 = a2-a0;
    consts[10] = a2;
  }
  return TRI_OK;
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

/* Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted: one controller step before saturation: disturbance observer, outer loop, envelope, reference attitude and rates, filtered error, RISE law, feedback-linearising torque, exact inverse allocation, and the next RISE and observer states.  CasADi: 965 instructions, 801 operations.
 * The body without the NULL checks, for callers in this file whose pointers cannot be NULL. */
static int tri_controller_update_body(const tri_params *p, const tri_gains *gains, const tri_measurement *y, const tri_reference *r, const tri_real A_inv[16], const tri_real limits[3], tri_real side_force, tri_real thrust_prev, const tri_real w[3], const tri_real z[3], const tri_real d[3], const tri_real est[10], tri_real rise_start, tri_real observer_start, tri_real dt, tri_command *cmd, tri_update *next) {
  tri_real probe; /* the sum of the results the others reach and of the inputs no result reaches
                     (codegen/nonfinite.py): finite if they all are */
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23, a24, a25, a26, a27, a28, a29, a30, a31, a32, a33, a34, a35, a36, a37, a38, a39, a40, a41, a42, a43, a44, a45, a46, a47, a48, a49, a50, a51, a52, a53, a54, a55, a56, a57, a58, a59, a60, a61, a62, a63, a64, a65, a66, a67, a68, a69, a70, a71, a72, a73, a74, a75, a76, a77, a78, a79, a80, a81, a82, a83, a84, a85, a86, a87, a88, a89, a90, a91, a92, a93, a94, a95, a96, a97, a98, a99, a100, a101, a102, a103, a104, a105, a106, a107, a108, a109, a110, a111, a112, a113, a114, a115, a116, a117, a118, a119, a120, a121, a122, a123, a124, a125, a126, a127, a128, a129, a130, a131, a132, a133, a134;
    a0 = A_inv[0];
    a1 = TRI_C(1.0);
    a2 = TRI_C(0.5);
    a3 = limits[2];
    probe = a3;
    a4 = a3*a3;
    a4 = a1+a4;
    a4 = TRI_SQRT(a4);
    a4 = a3/a4;
    a5 = (tri_real)(a2<a4);
    a6 = (a5!=TRI_C(0.0)?a2:TRI_C(0.0));
    a5 = (tri_real)(!(a5!=TRI_C(0.0)));
    a5 = (a5!=TRI_C(0.0)?a4:TRI_C(0.0));
    a6 = a6+a5;
    a5 = TRI_C(0.0);
    a4 = gains->observer;
    a7 = (tri_real)(a5<a4);
    a8 = est[9];
    a9 = (a7!=TRI_C(0.0)?a8:TRI_C(0.0));
    a10 = (tri_real)(!(a7!=TRI_C(0.0)));
    a11 = side_force;
    a12 = (a10!=TRI_C(0.0)?a11:TRI_C(0.0));
    a9 = a9+a12;
    a12 = gains->tail_side_force;
    probe += a12;
    a13 = a9*a12;
    a14 = r->psi_d;
    a15 = TRI_SIN(a14);
    a16 = r->xi_d_ddot[0];
    a17 = d[0];
    a18 = a16-a17;
    a19 = observer_start;
    a20 = a1-a19;
    a21 = z[0];
    a22 = dt;
    a23 = p->m;
    a24 = a22/a23;
    a25 = thrust_prev;
    a26 = y->eta[0];
    a27 = TRI_SIN(a26);
    a28 = y->eta[2];
    a29 = TRI_SIN(a28);
    a30 = a27*a29;
    a31 = TRI_COS(a28);
    a32 = TRI_COS(a26);
    a33 = a31*a32;
    a34 = y->eta[1];
    a35 = TRI_SIN(a34);
    a36 = a33*a35;
    a36 = a30+a36;
    a36 = a25*a36;
    a37 = a31*a27;
    a38 = a37*a35;
    a39 = a29*a32;
    a38 = a38-a39;
    a38 = a11*a38;
    a36 = a36-a38;
    a36 = a24*a36;
    a36 = a21+a36;
    a36 = a20*a36;
    a38 = y->xi_dot[0];
    a40 = a38*a19;
    a36 = a36+a40;
    a36 = (a7!=TRI_C(0.0)?a36:TRI_C(0.0));
    a41 = (a10!=TRI_C(0.0)?a38:TRI_C(0.0));
    a36 = a36+a41;
    a42 = r->xi_d_dot[0];
    a36 = a36-a42;
    a43 = gains->K_xi[3];
    a44 = a36*a43;
    a18 = a18-a44;
    a44 = z[1];
    a45 = a29*a35;
    a45 = a45*a32;
    a46 = a45-a37;
    a46 = a25*a46;
    a47 = a30*a35;
    a33 = a33+a47;
    a33 = a11*a33;
    a46 = a46-a33;
    a46 = a24*a46;
    a46 = a44+a46;
    a46 = a20*a46;
    a33 = y->xi_dot[1];
    a48 = a33*a19;
    a46 = a46+a48;
    a46 = (a7!=TRI_C(0.0)?a46:TRI_C(0.0));
    a49 = (a10!=TRI_C(0.0)?a33:TRI_C(0.0));
    a46 = a46+a49;
    a50 = r->xi_d_dot[1];
    a46 = a46-a50;
    a51 = gains->K_xi[4];
    a52 = a46*a51;
    a18 = a18-a52;
    a52 = z[2];
    a53 = a32*a25;
    a54 = a27*a11;
    a53 = a53-a54;
    a55 = a53/a23;
    a56 = TRI_COS(a34);
    a55 = a55*a56;
    a57 = p->g;
    a55 = a55-a57;
    a55 = a22*a55;
    a55 = a52+a55;
    a55 = a20*a55;
    a58 = y->xi_dot[2];
    a59 = a58*a19;
    a55 = a55+a59;
    a60 = (a7!=TRI_C(0.0)?a55:TRI_C(0.0));
    a61 = (a10!=TRI_C(0.0)?a58:TRI_C(0.0));
    a60 = a60+a61;
    a62 = r->xi_d_dot[2];
    a60 = a60-a62;
    a63 = gains->K_xi[5];
    a64 = a60*a63;
    a18 = a18-a64;
    a64 = est[0];
    a64 = a20*a64;
    a65 = y->xi[0];
    a66 = a19*a65;
    a64 = a64+a66;
    a66 = (a7!=TRI_C(0.0)?a64:TRI_C(0.0));
    a67 = (a10!=TRI_C(0.0)?a65:TRI_C(0.0));
    a66 = a66+a67;
    a67 = r->xi_d[0];
    a66 = a66-a67;
    a67 = gains->K_xi[0];
    a68 = a66*a67;
    a18 = a18-a68;
    a68 = est[1];
    a68 = a20*a68;
    a69 = y->xi[1];
    a70 = a19*a69;
    a68 = a68+a70;
    a70 = (a7!=TRI_C(0.0)?a68:TRI_C(0.0));
    a71 = (a10!=TRI_C(0.0)?a69:TRI_C(0.0));
    a70 = a70+a71;
    a71 = r->xi_d[1];
    a70 = a70-a71;
    a71 = gains->K_xi[1];
    a72 = a70*a71;
    a18 = a18-a72;
    a72 = est[2];
    a72 = a20*a72;
    a73 = y->xi[2];
    a19 = a19*a73;
    a72 = a72+a19;
    a19 = (a7!=TRI_C(0.0)?a72:TRI_C(0.0));
    a10 = (a10!=TRI_C(0.0)?a73:TRI_C(0.0));
    a19 = a19+a10;
    a10 = r->xi_d[2];
    a19 = a19-a10;
    a10 = gains->K_xi[2];
    a74 = a19*a10;
    a18 = a18-a74;
    a74 = a15*a18;
    a75 = TRI_COS(a14);
    a76 = r->xi_d_ddot[1];
    a77 = d[1];
    a78 = a76-a77;
    a79 = gains->K_xi[9];
    a80 = a36*a79;
    a78 = a78-a80;
    a80 = gains->K_xi[10];
    a81 = a46*a80;
    a78 = a78-a81;
    a81 = gains->K_xi[11];
    a82 = a60*a81;
    a78 = a78-a82;
    a82 = gains->K_xi[6];
    a83 = a66*a82;
    a78 = a78-a83;
    a83 = gains->K_xi[7];
    a84 = a70*a83;
    a78 = a78-a84;
    a84 = gains->K_xi[8];
    a85 = a19*a84;
    a78 = a78-a85;
    a85 = a75*a78;
    a86 = a74-a85;
    a87 = a86*a86;
    a78 = a15*a78;
    a18 = a75*a18;
    a88 = a78+a18;
    a89 = a88*a88;
    a87 = a87+a89;
    a89 = TRI_SQRT(a87);
    a5 = (tri_real)(a5<a89);
    a90 = gains->envelope;
    probe += a90;
    a2 = (tri_real)(a2<a90);
    a90 = r->xi_d_ddot[2];
    a91 = d[2];
    a92 = a90-a91;
    a93 = gains->K_xi[15];
    probe += a93;
    a36 = a36*a93;
    a92 = a92-a36;
    a36 = gains->K_xi[16];
    probe += a36;
    a46 = a46*a36;
    a92 = a92-a46;
    a46 = gains->K_xi[17];
    probe += a46;
    a60 = a60*a46;
    a92 = a92-a60;
    a60 = gains->K_xi[12];
    probe += a60;
    a66 = a66*a60;
    a92 = a92-a66;
    a66 = gains->K_xi[13];
    probe += a66;
    a70 = a70*a66;
    a92 = a92-a70;
    a70 = gains->K_xi[14];
    probe += a70;
    a19 = a19*a70;
    a92 = a92-a19;
    a92 = a92+a57;
    a19 = limits[0];
    probe += a19;
    a94 = (tri_real)(a92<a19);
    a95 = (tri_real)((a2!=TRI_C(0.0))&&(a94!=TRI_C(0.0)));
    a19 = (a95!=TRI_C(0.0)?a19:TRI_C(0.0));
    a95 = (tri_real)(!(a95!=TRI_C(0.0)));
    a96 = limits[1];
    probe += a96;
    a97 = (tri_real)(a96<a92);
    a98 = (tri_real)((a2!=TRI_C(0.0))&&(a97!=TRI_C(0.0)));
    a96 = (a98!=TRI_C(0.0)?a96:TRI_C(0.0));
    a98 = (tri_real)(!(a98!=TRI_C(0.0)));
    a98 = (a98!=TRI_C(0.0)?a92:TRI_C(0.0));
    a96 = a96+a98;
    a95 = (a95!=TRI_C(0.0)?a96:TRI_C(0.0));
    a19 = a19+a95;
    a95 = TRI_FABS(a9);
    a96 = a12*a95;
    a98 = a19*a23;
    a96 = a96/a98;
    a98 = (tri_real)(a6<a96);
    a92 = a6*a6;
    a99 = a1-a92;
    a99 = TRI_SQRT(a99);
    a99 = a6/a99;
    a100 = (a98!=TRI_C(0.0)?a99:TRI_C(0.0));
    a98 = (tri_real)(!(a98!=TRI_C(0.0)));
    a101 = a9*a9;
    a102 = a12*a12;
    a103 = a101*a102;
    a104 = a19*a19;
    a105 = a23*a23;
    a106 = a104*a105;
    a106 = a103/a106;
    a106 = a1-a106;
    a106 = TRI_SQRT(a106);
    a96 = a96/a106;
    a98 = (a98!=TRI_C(0.0)?a96:TRI_C(0.0));
    a100 = a100+a98;
    a98 = a3-a100;
    a100 = a100*a3;
    a100 = a1+a100;
    a98 = a98/a100;
    a100 = a19*a98;
    a96 = (tri_real)(a100<a89);
    a106 = (tri_real)((a5!=TRI_C(0.0))&&(a96!=TRI_C(0.0)));
    a106 = (tri_real)((a106!=TRI_C(0.0))&&(a2!=TRI_C(0.0)));
    a107 = a100/a89;
    a108 = (a106!=TRI_C(0.0)?a107:TRI_C(0.0));
    a106 = (tri_real)(!(a106!=TRI_C(0.0)));
    a106 = (a106!=TRI_C(0.0)?a1:TRI_C(0.0));
    a108 = a108+a106;
    a106 = a108*a86;
    a109 = a106*a106;
    a108 = a108*a88;
    a110 = a108*a108;
    a111 = a110+a104;
    a112 = a109+a111;
    a113 = TRI_SQRT(a112);
    a114 = a113*a23;
    a13 = a13/a114;
    a114 = (tri_real)(a6<a13);
    a115 = -a13;
    a115 = (tri_real)(a6<a115);
    a116 = (tri_real)((a114!=TRI_C(0.0))||(a115!=TRI_C(0.0)));
    a117 = (a116!=TRI_C(0.0)?a92:TRI_C(0.0));
    a116 = (tri_real)(!(a116!=TRI_C(0.0)));
    a118 = a112*a105;
    a103 = a103/a118;
    a116 = (a116!=TRI_C(0.0)?a103:TRI_C(0.0));
    a117 = a117+a116;
    a117 = a1-a117;
    a117 = TRI_SQRT(a117);
    a116 = a117*a23;
    a116 = a116*a113;
    a0 = a0*a116;
    a118 = A_inv[1];
    a119 = y->omega_body[1];
    a120 = y->omega_body[2];
    a121 = a119*a120;
    a122 = p->J[2];
    a123 = a121*a122;
    a124 = p->J[0];
    a125 = w[0];
    a126 = y->omega_body[0];
    a127 = a27/a56;
    a127 = a127*a119;
    a128 = a35*a127;
    a128 = a126+a128;
    a129 = a32/a56;
    a129 = a129*a120;
    a130 = a35*a129;
    a128 = a128+a130;
    a130 = gains->alpha_eta[0];
    a131 = TRI_SQRT(a111);
    a132 = a106/a131;
    a132 = TRI_ATAN(a132);
    a133 = (a114!=TRI_C(0.0)?a6:TRI_C(0.0));
    a114 = (tri_real)(!(a114!=TRI_C(0.0)));
    a134 = -a6;
    a134 = (a115!=TRI_C(0.0)?a134:TRI_C(0.0));
    a115 = (tri_real)(!(a115!=TRI_C(0.0)));
    a115 = (a115!=TRI_C(0.0)?a13:TRI_C(0.0));
    a134 = a134+a115;
    a114 = (a114!=TRI_C(0.0)?a134:TRI_C(0.0));
    a133 = a133+a114;
    a133 = a133/a117;
    a133 = TRI_ATAN(a133);
    a132 = a132-a133;
    a26 = a26-a132;
    a130 = a130*a26;
    a128 = a128+a130;
    a5 = (tri_real)((a5!=TRI_C(0.0))&&(a2!=TRI_C(0.0)));
    a5 = (tri_real)((a5!=TRI_C(0.0))&&(a96!=TRI_C(0.0)));
    a96 = (tri_real)((a2!=TRI_C(0.0))||(a94!=TRI_C(0.0)));
    a96 = (tri_real)((a2!=TRI_C(0.0))&&(a96!=TRI_C(0.0)));
    a2 = (tri_real)((a2!=TRI_C(0.0))||(a97!=TRI_C(0.0)));
    a96 = (tri_real)((a96!=TRI_C(0.0))&&(a2!=TRI_C(0.0)));
    a94 = (tri_real)((a94!=TRI_C(0.0))||(a97!=TRI_C(0.0)));
    a96 = (tri_real)((a96!=TRI_C(0.0))&&(a94!=TRI_C(0.0)));
    a96 = (tri_real)(!(a96!=TRI_C(0.0)));
    a94 = r->xi_d_dddot[2];
    probe += a94;
    a97 = a32*a31;
    a2 = a35*a97;
    a2 = a30+a2;
    a130 = a2*a25;
    a31 = a27*a31;
    a133 = a35*a31;
    a133 = a133-a39;
    a133 = a11*a133;
    a130 = a130-a133;
    a130 = a24*a130;
    a130 = a21+a130;
    a130 = a20*a130;
    a130 = a130+a40;
    a39 = est[6];
    a117 = a39*a4;
    a130 = a130+a117;
    a130 = (a7!=TRI_C(0.0)?a130:TRI_C(0.0));
    a130 = a130+a41;
    a130 = a130-a42;
    a60 = a130*a60;
    a94 = a94-a60;
    a45 = a45-a31;
    a31 = a45*a25;
    a47 = a97+a47;
    a47 = a11*a47;
    a31 = a31-a47;
    a31 = a24*a31;
    a31 = a44+a31;
    a31 = a20*a31;
    a31 = a31+a48;
    a60 = est[7];
    a42 = a60*a4;
    a31 = a31+a42;
    a31 = (a7!=TRI_C(0.0)?a31:TRI_C(0.0));
    a31 = a31+a49;
    a31 = a31-a50;
    a66 = a31*a66;
    a94 = a94-a66;
    a66 = a56/a23;
    a53 = a66*a53;
    a53 = a53-a57;
    a53 = a22*a53;
    a52 = a52+a53;
    a52 = a20*a52;
    a52 = a52+a59;
    a59 = est[8];
    a53 = a59*a4;
    a52 = a52+a53;
    a7 = (a7!=TRI_C(0.0)?a52:TRI_C(0.0));
    a7 = a7+a61;
    a7 = a7-a62;
    a70 = a7*a70;
    a94 = a94-a70;
    a70 = a2*a116;
    a70 = a70-a133;
    a70 = a70/a23;
    a70 = a17+a70;
    a133 = est[3];
    a62 = a133*a4;
    a70 = a70+a62;
    a70 = a70-a16;
    a93 = a70*a93;
    a94 = a94-a93;
    a45 = a45*a116;
    a45 = a45-a47;
    a45 = a45/a23;
    a45 = a77+a45;
    a47 = est[4];
    a93 = a47*a4;
    a45 = a45+a93;
    a45 = a45-a76;
    a36 = a45*a36;
    a94 = a94-a36;
    a36 = est[5];
    a76 = a36*a4;
    a76 = a91+a76;
    a16 = a32*a116;
    a16 = a16-a54;
    a66 = a66*a16;
    a66 = a76+a66;
    a66 = a66-a90;
    a66 = a66-a57;
    a46 = a66*a46;
    a94 = a94-a46;
    a46 = a4*a4;
    a57 = TRI_C(3.0);
    a90 = a46/a57;
    a16 = a90*a36;
    a94 = a94-a16;
    a98 = a98/a89;
    a98 = a94*a98;
    a16 = a98*a86;
    a16 = (a96!=TRI_C(0.0)?a16:TRI_C(0.0));
    a54 = a12/a23;
    a61 = a54/a19;
    a52 = a95*a61;
    a50 = (tri_real)(a6<a52);
    a49 = (tri_real)(!(a50!=TRI_C(0.0)));
    a50 = (a50!=TRI_C(0.0)?a99:TRI_C(0.0));
    a102 = a102/a104;
    a102 = a102/a105;
    a101 = a102*a101;
    a105 = a1-a101;
    a99 = TRI_SQRT(a105);
    a52 = a52/a99;
    a52 = (a49!=TRI_C(0.0)?a52:TRI_C(0.0));
    a50 = a50+a52;
    a52 = a50*a3;
    a52 = a1+a52;
    a41 = a3/a52;
    a3 = a3-a50;
    a41 = a41*a3;
    a41 = a1+a41;
    a41 = a41/a52;
    a52 = a11-a8;
    a3 = a4*a52;
    a61 = a61/a99;
    a50 = a95/a105;
    a50 = a50*a102;
    a50 = a50*a9;
    a102 = (a9>TRI_C(0.0)?TRI_C(1.0):(a9<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a50 = a50+a102;
    a61 = a61*a50;
    a61 = a3*a61;
    a95 = a95/a23;
    a95 = a95/a104;
    a95 = a95/a99;
    a95 = a95*a12;
    a101 = a101/a105;
    a101 = a1+a101;
    a95 = a95*a101;
    a95 = a94*a95;
    a95 = -a95;
    a95 = (a96!=TRI_C(0.0)?a95:TRI_C(0.0));
    a61 = a61+a95;
    a41 = a41*a61;
    a61 = a19/a89;
    a41 = a41*a61;
    a61 = a41*a86;
    a61 = (a49!=TRI_C(0.0)?a61:TRI_C(0.0));
    a16 = a16-a61;
    a16 = (a5!=TRI_C(0.0)?a16:TRI_C(0.0));
    a61 = r->xi_d_dddot[0];
    a67 = a130*a67;
    a61 = a61-a67;
    a71 = a31*a71;
    a61 = a61-a71;
    a10 = a7*a10;
    a61 = a61-a10;
    a43 = a70*a43;
    a61 = a61-a43;
    a51 = a45*a51;
    a61 = a61-a51;
    a63 = a66*a63;
    a61 = a61-a63;
    a63 = a90*a133;
    a61 = a61-a63;
    a63 = a15*a61;
    a51 = r->psi_d_dot;
    a18 = a18+a78;
    a18 = a51*a18;
    a63 = a63+a18;
    a18 = r->xi_d_dddot[1];
    a130 = a130*a82;
    a18 = a18-a130;
    a31 = a31*a83;
    a18 = a18-a31;
    a7 = a7*a84;
    a18 = a18-a7;
    a70 = a70*a79;
    a18 = a18-a70;
    a45 = a45*a80;
    a18 = a18-a45;
    a66 = a66*a81;
    a18 = a18-a66;
    a90 = a90*a47;
    a18 = a18-a90;
    a90 = a75*a18;
    a63 = a63-a90;
    a107 = (a5!=TRI_C(0.0)?a107:TRI_C(0.0));
    a90 = (tri_real)(!(a5!=TRI_C(0.0)));
    a90 = (a90!=TRI_C(0.0)?a1:TRI_C(0.0));
    a107 = a107+a90;
    a89 = a89*a87;
    a100 = a100/a89;
    a89 = a100*a86;
    a87 = a89*a86;
    a87 = -a87;
    a87 = (a5!=TRI_C(0.0)?a87:TRI_C(0.0));
    a87 = a107+a87;
    a87 = a63*a87;
    a16 = a16+a87;
    a100 = a100*a88;
    a75 = a75*a61;
    a15 = a15*a18;
    a75 = a75+a15;
    a85 = a85-a74;
    a85 = a51*a85;
    a75 = a75+a85;
    a85 = a100*a75;
    a85 = a85*a86;
    a85 = -a85;
    a85 = (a5!=TRI_C(0.0)?a85:TRI_C(0.0));
    a16 = a16+a85;
    a109 = a109/a111;
    a109 = a1+a109;
    a85 = a16/a109;
    a85 = a85/a131;
    a86 = a54/a113;
    a74 = a86*a9;
    a15 = (tri_real)(a6<a74);
    a74 = -a74;
    a6 = (tri_real)(a6<a74);
    a15 = (tri_real)((a15!=TRI_C(0.0))||(a6!=TRI_C(0.0)));
    a6 = (tri_real)(!(a15!=TRI_C(0.0)));
    a3 = a3*a86;
    a98 = a98*a88;
    a98 = (a96!=TRI_C(0.0)?a98:TRI_C(0.0));
    a41 = a41*a88;
    a49 = (a49!=TRI_C(0.0)?a41:TRI_C(0.0));
    a98 = a98-a49;
    a98 = (a5!=TRI_C(0.0)?a98:TRI_C(0.0));
    a100 = a100*a88;
    a100 = -a100;
    a100 = (a5!=TRI_C(0.0)?a100:TRI_C(0.0));
    a107 = a107+a100;
    a75 = a75*a107;
    a98 = a98+a75;
    a89 = a89*a63;
    a89 = a89*a88;
    a89 = -a89;
    a5 = (a5!=TRI_C(0.0)?a89:TRI_C(0.0));
    a98 = a98+a5;
    a5 = a98*a108;
    a89 = a94*a19;
    a89 = (a96!=TRI_C(0.0)?a89:TRI_C(0.0));
    a5 = a5+a89;
    a5 = a5/a131;
    a54 = a54*a9;
    a113 = a113*a112;
    a54 = a54/a113;
    a131 = a54*a131;
    a131 = a5*a131;
    a54 = a54*a106;
    a16 = a16*a54;
    a131 = a131+a16;
    a3 = a3-a131;
    a3 = (a6!=TRI_C(0.0)?a3:TRI_C(0.0));
    a15 = (a15!=TRI_C(0.0)?a92:TRI_C(0.0));
    a6 = (a6!=TRI_C(0.0)?a103:TRI_C(0.0));
    a15 = a15+a6;
    a15 = a1-a15;
    a15 = TRI_SQRT(a15);
    a3 = a3/a15;
    a85 = a85-a3;
    a111 = TRI_C(1.0)/a111;
    a111 = a111/a109;
    a111 = a111*a5;
    a111 = a111*a106;
    a85 = a85-a111;
    a128 = a128-a85;
    a111 = gains->k_s[0];
    a111 = a1+a111;
    a111 = a128*a111;
    a106 = rise_start;
    a5 = a111*a106;
    a125 = a125+a5;
    a5 = a125-a111;
    a109 = w[2];
    a127 = a127+a129;
    a129 = gains->alpha_eta[2];
    a3 = a28-a14;
    a15 = TRI_C(6.283185307179586);
    a6 = TRI_C(3.141592653589793);
    a6 = a6+a28;
    a6 = a6-a14;
    a6 = a6/a15;
    a6 = TRI_FLOOR(a6);
    a15 = a15*a6;
    a3 = a3-a15;
    a129 = a129*a3;
    a127 = a127+a129;
    a127 = a127-a51;
    a129 = gains->k_s[2];
    a129 = a1+a129;
    a129 = a127*a129;
    a15 = a129*a106;
    a109 = a109+a15;
    a15 = a109-a129;
    a6 = a35*a15;
    a6 = a5-a6;
    a28 = a32*a119;
    a103 = a27*a120;
    a92 = a28-a103;
    a131 = a27*a119;
    a16 = a32*a120;
    a54 = a131+a16;
    a113 = a92*a54;
    a6 = a6-a113;
    a6 = a124*a6;
    a123 = a123+a6;
    a6 = p->J[1];
    a121 = a121*a6;
    a123 = a123-a121;
    a118 = a118*a123;
    a0 = a0+a118;
    a118 = A_inv[2];
    a120 = a126*a120;
    a121 = a120*a124;
    a113 = w[1];
    a112 = gains->alpha_eta[1];
    a9 = a108/a19;
    a9 = TRI_ATAN(a9);
    a34 = a34-a9;
    a112 = a112*a34;
    a28 = a28+a112;
    a94 = a94/a19;
    a94 = a94*a108;
    a96 = (a96!=TRI_C(0.0)?a94:TRI_C(0.0));
    a98 = a98-a96;
    a98 = a98/a19;
    a110 = a110/a104;
    a110 = a1+a110;
    a98 = a98/a110;
    a28 = a28-a98;
    a28 = a28-a103;
    a103 = gains->k_s[1];
    a103 = a1+a103;
    a103 = a28*a103;
    a106 = a103*a106;
    a113 = a113+a106;
    a106 = a113-a103;
    a110 = a32*a106;
    a54 = a54/a56;
    a104 = a35/a56;
    a131 = a104*a131;
    a131 = a126+a131;
    a104 = a104*a16;
    a131 = a131+a104;
    a104 = a32*a131;
    a104 = a104*a56;
    a16 = a27*a92;
    a96 = a35*a16;
    a104 = a104-a96;
    a104 = a54*a104;
    a110 = a110+a104;
    a104 = a27*a56;
    a104 = a104*a15;
    a110 = a110+a104;
    a16 = a131*a16;
    a110 = a110-a16;
    a110 = a6*a110;
    a121 = a121+a110;
    a120 = a120*a122;
    a121 = a121-a120;
    a118 = a118*a121;
    a0 = a0+a118;
    a118 = A_inv[3];
    a126 = a126*a119;
    a6 = a126*a6;
    a119 = a32*a56;
    a119 = a119*a15;
    a92 = a32*a92;
    a120 = a131*a92;
    a119 = a119-a120;
    a92 = a35*a92;
    a131 = a131*a27;
    a131 = a131*a56;
    a92 = a92+a131;
    a54 = a54*a92;
    a119 = a119-a54;
    a27 = a27*a106;
    a119 = a119-a27;
    a122 = a122*a119;
    a6 = a6+a122;
    a126 = a126*a124;
    a6 = a6-a126;
    a118 = a118*a6;
    a0 = a0+a118;
    cmd->f[0] = a0;
    probe += a0;
    a0 = A_inv[4];
    a0 = a0*a116;
    a118 = A_inv[5];
    a118 = a118*a123;
    a0 = a0+a118;
    a118 = A_inv[6];
    a118 = a118*a121;
    a0 = a0+a118;
    a118 = A_inv[7];
    a118 = a118*a6;
    a0 = a0+a118;
    cmd->f[1] = a0;
    probe += a0;
    a0 = A_inv[10];
    a0 = a0*a121;
    a118 = A_inv[11];
    a118 = a118*a6;
    a0 = a0+a118;
    a118 = A_inv[8];
    a118 = a118*a116;
    a0 = a0+a118;
    a118 = a0*a0;
    a126 = A_inv[12];
    a126 = a126*a116;
    a124 = A_inv[14];
    a124 = a124*a121;
    a126 = a126+a124;
    a124 = A_inv[15];
    a124 = a124*a6;
    a126 = a126+a124;
    a124 = a126*a126;
    a118 = a118+a124;
    a118 = TRI_SQRT(a118);
    cmd->f[2] = a118;
    probe += a118;
    a118 = a126/a0;
    a118 = TRI_ATAN(a118);
    cmd->delta = a118;
    probe += a118;
    cmd->T = a116;
    cmd->tau[0] = a123;
    cmd->tau[1] = a121;
    cmd->tau[2] = a6;
    cmd->eta_d[0] = a132;
    cmd->eta_d[1] = a9;
    cmd->eta_d[2] = a14;
    cmd->eta_d_dot[0] = a85;
    cmd->eta_d_dot[1] = a98;
    cmd->eta_d_dot[2] = a51;
    cmd->e[0] = a26;
    cmd->e[1] = a34;
    cmd->e[2] = a3;
    cmd->s[0] = a128;
    cmd->s[1] = a28;
    cmd->s[2] = a127;
    cmd->u[0] = a5;
    cmd->u[1] = a106;
    cmd->u[2] = a15;
    cmd->d_hat[0] = a17;
    cmd->d_hat[1] = a77;
    cmd->d_hat[2] = a91;
    next->tail_a = a0;
    next->side_force = a126;
    next->w_now[0] = a125;
    next->w_now[1] = a113;
    next->w_now[2] = a109;
    a126 = gains->beta_eta[0];
    a111 = a111*a126;
    a126 = gains->h_eta[0];
    a128 = (a128>TRI_C(0.0)?TRI_C(1.0):(a128<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a126 = a126*a128;
    a111 = a111+a126;
    a111 = a22*a111;
    a125 = a125-a111;
    next->w_next[0] = a125;
    probe += a125;
    a125 = gains->beta_eta[1];
    a103 = a103*a125;
    a125 = gains->h_eta[1];
    a28 = (a28>TRI_C(0.0)?TRI_C(1.0):(a28<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a125 = a125*a28;
    a103 = a103+a125;
    a103 = a22*a103;
    a113 = a113-a103;
    next->w_next[1] = a113;
    probe += a113;
    a113 = gains->beta_eta[2];
    a129 = a129*a113;
    a113 = gains->h_eta[2];
    a127 = (a127>TRI_C(0.0)?TRI_C(1.0):(a127<TRI_C(0.0)?TRI_C(-1.0):TRI_C(0.0)));
    a113 = a113*a127;
    a129 = a129+a113;
    a129 = a22*a129;
    a109 = a109-a129;
    next->w_next[2] = a109;
    probe += a109;
    next->lift = a19;
    a2 = a25*a2;
    a19 = a35*a37;
    a109 = a32*a29;
    a19 = a19-a109;
    a19 = a11*a19;
    a2 = a2-a19;
    a2 = a24*a2;
    a21 = a21+a2;
    a21 = a20*a21;
    a21 = a21+a40;
    a62 = a17+a62;
    a62 = a22*a62;
    a62 = a21+a62;
    next->z_next[0] = a62;
    probe += a62;
    a32 = a35*a32;
    a32 = a32*a29;
    a32 = a32-a37;
    a25 = a25*a32;
    a35 = a35*a30;
    a97 = a97+a35;
    a11 = a11*a97;
    a25 = a25-a11;
    a24 = a24*a25;
    a44 = a44+a24;
    a20 = a20*a44;
    a20 = a20+a48;
    a93 = a77+a93;
    a93 = a22*a93;
    a93 = a20+a93;
    next->z_next[1] = a93;
    probe += a93;
    a76 = a22*a76;
    a76 = a55+a76;
    next->z_next[2] = a76;
    probe += a76;
    a46 = a22*a46;
    a46 = a46/a57;
    a76 = a46*a133;
    a17 = a17+a76;
    next->d_next[0] = a17;
    probe += a17;
    a17 = a46*a47;
    a77 = a77+a17;
    next->d_next[1] = a77;
    probe += a77;
    a46 = a46*a36;
    a91 = a91+a46;
    next->d_next[2] = a91;
    probe += a91;
    a117 = a21+a117;
    a117 = a22*a117;
    a117 = a64+a117;
    next->est_next[0] = a117;
    probe += a117;
    a42 = a20+a42;
    a42 = a22*a42;
    a42 = a68+a42;
    next->est_next[1] = a42;
    probe += a42;
    a53 = a55+a53;
    a53 = a22*a53;
    a53 = a72+a53;
    next->est_next[2] = a53;
    probe += a53;
    a22 = a22*a4;
    a57 = a57*a22;
    a1 = a1+a57;
    a57 = a57/a1;
    a1 = gains->innovation_limit[1];
    probe += a1;
    a21 = a21-a38;
    a38 = -a21;
    a4 = (tri_real)(a1<a38);
    a53 = (a4!=TRI_C(0.0)?a1:TRI_C(0.0));
    a4 = (tri_real)(!(a4!=TRI_C(0.0)));
    a21 = (tri_real)(a1<a21);
    a42 = -a1;
    a117 = (a21!=TRI_C(0.0)?a42:TRI_C(0.0));
    a21 = (tri_real)(!(a21!=TRI_C(0.0)));
    a21 = (a21!=TRI_C(0.0)?a38:TRI_C(0.0));
    a117 = a117+a21;
    a4 = (a4!=TRI_C(0.0)?a117:TRI_C(0.0));
    a53 = a53+a4;
    a53 = a53-a133;
    a53 = a57*a53;
    a133 = a133+a53;
    next->est_next[3] = a133;
    probe += a133;
    a20 = a20-a33;
    a33 = -a20;
    a133 = (tri_real)(a1<a33);
    a53 = (a133!=TRI_C(0.0)?a1:TRI_C(0.0));
    a133 = (tri_real)(!(a133!=TRI_C(0.0)));
    a20 = (tri_real)(a1<a20);
    a4 = (a20!=TRI_C(0.0)?a42:TRI_C(0.0));
    a20 = (tri_real)(!(a20!=TRI_C(0.0)));
    a20 = (a20!=TRI_C(0.0)?a33:TRI_C(0.0));
    a4 = a4+a20;
    a133 = (a133!=TRI_C(0.0)?a4:TRI_C(0.0));
    a53 = a53+a133;
    a53 = a53-a47;
    a53 = a57*a53;
    a47 = a47+a53;
    next->est_next[4] = a47;
    probe += a47;
    a55 = a55-a58;
    a58 = -a55;
    a47 = (tri_real)(a1<a58);
    a53 = (a47!=TRI_C(0.0)?a1:TRI_C(0.0));
    a47 = (tri_real)(!(a47!=TRI_C(0.0)));
    a1 = (tri_real)(a1<a55);
    a42 = (a1!=TRI_C(0.0)?a42:TRI_C(0.0));
    a1 = (tri_real)(!(a1!=TRI_C(0.0)));
    a1 = (a1!=TRI_C(0.0)?a58:TRI_C(0.0));
    a42 = a42+a1;
    a47 = (a47!=TRI_C(0.0)?a42:TRI_C(0.0));
    a53 = a53+a47;
    a53 = a53-a36;
    a53 = a57*a53;
    a36 = a36+a53;
    next->est_next[5] = a36;
    probe += a36;
    a36 = gains->innovation_limit[0];
    probe += a36;
    a64 = a64-a65;
    a65 = -a64;
    a53 = (tri_real)(a36<a65);
    a47 = (a53!=TRI_C(0.0)?a36:TRI_C(0.0));
    a53 = (tri_real)(!(a53!=TRI_C(0.0)));
    a64 = (tri_real)(a36<a64);
    a42 = -a36;
    a1 = (a64!=TRI_C(0.0)?a42:TRI_C(0.0));
    a64 = (tri_real)(!(a64!=TRI_C(0.0)));
    a64 = (a64!=TRI_C(0.0)?a65:TRI_C(0.0));
    a1 = a1+a64;
    a53 = (a53!=TRI_C(0.0)?a1:TRI_C(0.0));
    a47 = a47+a53;
    a47 = a47-a39;
    a47 = a57*a47;
    a39 = a39+a47;
    next->est_next[6] = a39;
    probe += a39;
    a68 = a68-a69;
    a69 = -a68;
    a39 = (tri_real)(a36<a69);
    a47 = (a39!=TRI_C(0.0)?a36:TRI_C(0.0));
    a39 = (tri_real)(!(a39!=TRI_C(0.0)));
    a68 = (tri_real)(a36<a68);
    a53 = (a68!=TRI_C(0.0)?a42:TRI_C(0.0));
    a68 = (tri_real)(!(a68!=TRI_C(0.0)));
    a68 = (a68!=TRI_C(0.0)?a69:TRI_C(0.0));
    a53 = a53+a68;
    a39 = (a39!=TRI_C(0.0)?a53:TRI_C(0.0));
    a47 = a47+a39;
    a47 = a47-a60;
    a47 = a57*a47;
    a60 = a60+a47;
    next->est_next[7] = a60;
    probe += a60;
    a72 = a72-a73;
    a73 = -a72;
    a60 = (tri_real)(a36<a73);
    a47 = (a60!=TRI_C(0.0)?a36:TRI_C(0.0));
    a60 = (tri_real)(!(a60!=TRI_C(0.0)));
    a36 = (tri_real)(a36<a72);
    a42 = (a36!=TRI_C(0.0)?a42:TRI_C(0.0));
    a36 = (tri_real)(!(a36!=TRI_C(0.0)));
    a36 = (a36!=TRI_C(0.0)?a73:TRI_C(0.0));
    a42 = a42+a36;
    a60 = (a60!=TRI_C(0.0)?a42:TRI_C(0.0));
    a47 = a47+a60;
    a47 = a47-a59;
    a57 = a57*a47;
    a59 = a59+a57;
    next->est_next[8] = a59;
    probe += a59;
    a22 = a22*a52;
    a8 = a8+a22;
    next->est_next[9] = a8;
    probe += a8;
  }
  if (!(probe - probe == TRI_C(0.0))) return TRI_ERR_NUMERIC;
  return TRI_OK;
}

int tri_controller_update(const tri_params *p, const tri_gains *gains, const tri_measurement *y, const tri_reference *r, const tri_real A_inv[16], const tri_real limits[3], tri_real side_force, tri_real thrust_prev, const tri_real w[3], const tri_real z[3], const tri_real d[3], const tri_real est[10], tri_real rise_start, tri_real observer_start, tri_real dt, tri_command *cmd, tri_update *next) {
  if (!p || !gains || !y || !r || !A_inv || !limits || !w || !z || !d || !est || !cmd || !next) return TRI_ERR_NULL;
  return tri_controller_update_body(p, gains, y, r, A_inv, limits, side_force, thrust_prev, w, z, d, est, rise_start, observer_start, dt, cmd, next);
}

/* Disarm *c: every step returns status and holds f = 0, delta = 0. */
static int tri_disarm(tri_controller *c, int status) {
  int i;
  c->status = status;
  c->started = 0;
  c->side_force = c->thrust_last = TRI_C(0.0);
  c->delta_last = TRI_C(0.0);
  c->servo_cs[0] = TRI_C(1.0), c->servo_cs[1] = TRI_C(0.0);
  c->servo_est = c->servo_end[0] = c->servo_end[1] = TRI_C(0.0);
  for (i = 0; i < 3; ++i) c->w[i] = c->z[i] = c->d[i] = c->q[i] = c->f_last[i] = c->slew_cs[i] = TRI_C(0.0);
  for (i = 0; i < 10; ++i) c->est[i] = TRI_C(0.0);
  /* no slew kept yet: a slew delta_rate_max dt is never negative, so the first saturated step computes its cos
     and sin, also when a subnormal dt makes it 0 (which the cached 0 had matched, with cos and sin 0) */
  c->slew_cs[0] = TRI_C(-1.0);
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

/* Whether the exact inverse (f, delta, tail_a = f3 cos(delta)) is within every limit, the servo
 * within [lo, hi]; then it is the command.  Inline, so that an unsaturated step pays a few compares
 * and no call. */
static int tri_within_limits(const tri_params *p, tri_real lo, tri_real hi, tri_real tail_a, const tri_real f[3],
                             tri_real delta) {
  return tail_a > TRI_C(0.0) && delta >= lo && delta <= hi && f[0] >= p->f_min && f[0] <= p->f_max &&
         f[1] >= p->f_min && f[1] <= p->f_max && f[2] >= p->f_min && f[2] <= p->f_max;
}

/* The saturating allocation works on Eq. (3) in (u, v, a, b) = (f1 + f2, f1 - f2, f3 cos(delta),
 * f3 sin(delta)) (derive.allocation.reduced_rows): tau_phi = ROLL_V v, T = u + a,
 * tau_theta = PITCH_U u + PITCH_A a + PITCH_B b, tau_psi = YAW_U u + YAW_A a + YAW_B b, where NAME
 * (in the comments) is the entry A[TRI_A_NAME] of tri_allocation_matrix.  The tail's thrust (a, b)
 * lies in the sector annulus S: f3 in [f_min, f_max], delta in the window [lo, hi]. */
/* The entries of A the allocation reads, named from the derivation (airframes.tricopter.allocation_entries, whose
 * structure derive.allocation.matrix_entries checks: generation fails where it does not hold). */
enum {
  TRI_A_ROLL_V = 4, /* tau_phi per v [m]: the front motors' lever l cos(alpha) */
  TRI_A_PITCH_U = 8, /* tau_theta per u [m]: -l sin(alpha), the front motors ahead */
  TRI_A_PITCH_A = 10, /* tau_theta per a3 [m]: the tail's lever l3 */
  TRI_A_PITCH_B = 11, /* tau_theta per b3 [m]: the tail's reaction torque, -k */
  TRI_A_YAW_U = 12, /* tau_psi per u [m]: the front rotors' reaction torque, -k */
  TRI_A_YAW_A = 14, /* tau_psi per a3 [m]: the tail's reaction torque, k */
  TRI_A_YAW_B = 15 /* tau_psi per b3 [m]: the tail's side force on its lever, l3 */
};
typedef struct {
  const tri_real *A, *consts;         /* tri_allocation_matrix and tri_allocation_constants of the parameters */
  tri_real f_min, f_max, tol;         /* [N]; tol: what rounding may leave off a limit */
  tri_real lo, hi, c_lo, s_lo, c_hi, s_hi; /* the window [rad] and its edges' (cos, sin) */
  tri_real u_lo, u_hi, c;             /* set by tri_saturate's level 1: u's range, the pitch demand */
} tri_alloc;

/* *s for the window [lo, hi] with edges (c_lo, s_lo), (c_hi, s_hi), the limits of *p. */
static void tri_alloc_setup(tri_alloc *s, const tri_params *p, const tri_real A[16], const tri_real *consts, tri_real lo,
                            tri_real hi, const tri_real edges[4]) {
  s->A = A, s->consts = consts, s->f_min = p->f_min, s->f_max = p->f_max, s->tol = TRI_ALLOC_TOL * p->f_max;
  s->lo = lo, s->hi = hi, s->c_lo = edges[0], s->s_lo = edges[1], s->c_hi = edges[2], s->s_hi = edges[3];
}

/* tri_controller.alloc, tri_allocation_constants of the parameters: what the saturating allocation needs of them
 * alone (airframes.tricopter.tables.ALLOCATION_CONSTANT_FIELDS, derive.allocation.saturation_constants). */
enum {
  TRI_ALLOC_COS_MAX = 0, /* [-] cos(delta_max) */
  TRI_ALLOC_SIN_MAX = 1, /* [-] sin(delta_max) */
  TRI_ALLOC_RHO = 2, /* [m] |(PITCH_A, PITCH_B)|, the largest pitch torque of a unit tail thrust */
  TRI_ALLOC_MOST_DELTA = 3, /* [rad] the servo angle of that largest pitch lever, atan2(PITCH_B, PITCH_A) */
  TRI_ALLOC_MOST_A = 4, /* [N] a of the tail thrust f_max along that angle, f_max PITCH_A / rho */
  TRI_ALLOC_MOST_B = 5, /* [N] b of it, f_max PITCH_B / rho */
  TRI_ALLOC_GRAD_A = 6, /* [N] a of f_max times the unit gradient of the thrust over (a, b) at fixed pitch torque, f_max (PITCH_U - PITCH_A) / |(PITCH_U - PITCH_A, -PITCH_B)| */
  TRI_ALLOC_GRAD_B = 7, /* [N] b of it, -f_max PITCH_B / |(PITCH_U - PITCH_A, -PITCH_B)| */
  TRI_ALLOC_DET = 8, /* [m] PITCH_A - PITCH_U > 0, the determinant of the rows T and tau_theta in (u, a) */
  TRI_ALLOC_A1 = 9, /* [-] -PITCH_B / det: how a moves with b at fixed thrust and pitch torque */
  TRI_ALLOC_YAW1 = 10, /* [m] (YAW_A - YAW_U) a1 + YAW_B > 0: how the yaw torque moves with b there */
  TRI_N_ALLOC = 11
};

/* Whether (a, b) lies between the window's edges (a convex cone: the window is narrower than pi), and
 * ahead (a >= 0: |delta| < pi/2), which a window of one angle, whose edges bound a line, needs. */
static int tri_in_window(const tri_alloc *s, tri_real a, tri_real b) {
  return s->c_lo * b - s->s_lo * a >= -s->tol && a * s->s_hi - b * s->c_hi >= -s->tol && a >= -s->tol;
}

/* Narrows [*lo, *hi] to the b with c0 + c1 b >= 0 (to empty, *hi = -inf, if there are none). */
static void tri_cut(tri_real c0, tri_real c1, tri_real *lo, tri_real *hi) {
  if (c1 > TRI_C(0.0)) {
    if (-c0 / c1 > *lo) *lo = -c0 / c1;
  } else if (c1 < TRI_C(0.0)) {
    if (-c0 / c1 < *hi) *hi = -c0 / c1;
  } else if (c0 < TRI_C(0.0)) {
    *hi = -TRI_INF;
  }
}

/* The roots r0 <= r1 of (a0 + a1 b)^2 + b^2 = R^2 in b, n = a1^2 + 1; 0 if the line misses the circle. */
static int tri_circle(tri_real a0, tri_real a1, tri_real n, tri_real R, tri_real tol, tri_real *r0, tri_real *r1) {
  const tri_real disc = R * R * n - a0 * a0;
  tri_real h;
  if (disc < -TRI_C(2.0) * R * tol * n) return 0;
  h = disc > TRI_C(0.0) ? TRI_SQRT(disc) : TRI_C(0.0);
  *r0 = (-a0 * a1 - h) / n;
  *r1 = (-a0 * a1 + h) / n;
  return 1;
}

/* Levels 2 and 3 on the thrust T: the feasible points with thrust T are (a0 + a1 b, b), u = T - a,
 * from the rows T and tau_theta, a0 = (c - PITCH_U T) / (PITCH_A - PITCH_U), for b in up to two intervals
 * iv[0..1], iv[2..3] (the inner circle f3 = f_min cuts one in two).  Returns the number of intervals. */
static int tri_thrust_line(const tri_alloc *s, tri_real T, tri_real a0, tri_real iv[4]) {
  const tri_real a1 = s->consts[TRI_ALLOC_A1], n = a1 * a1 + TRI_C(1.0), u0 = T - a0;
  tri_real lo, hi, r0, r1, slack = TRI_C(0.0);
  int pass;
  if (!tri_circle(a0, a1, n, s->f_max, s->tol, &r0, &r1)) return 0;
  /* the exact interval; if rounding empties it, the one tol allows, as the point its limits meet at */
  for (pass = 0; pass < 2; ++pass, slack = s->tol) {
    lo = r0, hi = r1;
    tri_cut(u0 - s->u_lo + slack, -a1, &lo, &hi);
    tri_cut(s->u_hi - u0 + slack, a1, &lo, &hi);
    tri_cut(-s->s_lo * a0 + slack, s->c_lo - s->s_lo * a1, &lo, &hi);
    tri_cut(s->s_hi * a0 + slack, s->s_hi * a1 - s->c_hi, &lo, &hi);
    if (lo <= hi) break;
  }
  if (lo > hi) return 0;
  if (pass) lo = hi = TRI_C(0.5) * (lo + hi);
  iv[0] = lo, iv[1] = hi;
  if (s->f_min > TRI_C(0.0) && tri_circle(a0, a1, n, s->f_min, TRI_C(0.0), &r0, &r1) && r1 > r0 && r1 > lo &&
      r0 < hi) { /* the inner circle removes (r0, r1) */
    if (r0 <= lo) return r1 <= hi ? (iv[0] = r1, 1) : 0;
    iv[1] = r0;
    if (r1 >= hi) return 1;
    iv[2] = r1, iv[3] = hi;
    return 2;
  }
  return 1;
}

/* Level 2's choice among points (a, b) of S with front sum u, when no point has thrust T (level 2):
 * the point, its miss |thrust - T| and the next nearest miss of another point; and level 3's, where
 * two misses are equal to rounding (the window symmetric about the thrust's gradient, as the slew
 * window after a step at the outer circle's most thrust is): of the points with a miss up to next, the
 * one whose yaw is nearest the demand's (yaw_miss). */
typedef struct {
  tri_real T, yaw; /* the demand's thrust and yaw torque */
  tri_real miss, next, yaw_miss, a, b, u;
  int level; /* 2, or 3 on the second pass (tri_closest_thrust) */
} tri_pick;

/* |yaw torque - the demand's| at the point (a, b) with front sum u. */
static tri_real tri_yaw_miss(const tri_alloc *s, const tri_pick *pk, tri_real a, tri_real b, tri_real u) {
  return TRI_FABS(s->A[TRI_A_YAW_U] * u + s->A[TRI_A_YAW_A] * a + s->A[TRI_A_YAW_B] * b - pk->yaw);
}

/* Whether (a, b) is another point than pk's, beyond rounding. */
static int tri_other(const tri_alloc *s, const tri_pick *pk, tri_real a, tri_real b) {
  return TRI_FABS(a - pk->a) > s->tol || TRI_FABS(b - pk->b) > s->tol;
}

/* The point (a, b) of S with front sum u, as a candidate of pk's level; one test for most of them.
 * next counts other points only: a window of one angle (the servo-aware allocation's) makes two of
 * every edge's candidate, which is no tie and needs no second pass. */
static void tri_candidate(const tri_alloc *s, tri_real a, tri_real b, tri_real u, tri_pick *pk) {
  const tri_real gap = TRI_FABS(u + a - pk->T);
  if (!(gap <= pk->next)) return;
  if (pk->level == 2) {
    if (gap < pk->miss) {
      if (tri_other(s, pk, a, b)) pk->next = pk->miss;
      pk->miss = gap, pk->a = a, pk->b = b, pk->u = u;
    } else if (tri_other(s, pk, a, b)) {
      pk->next = gap;
    }
  } else {
    const tri_real yaw_gap = tri_yaw_miss(s, pk, a, b, u);
    if (yaw_gap < pk->yaw_miss) pk->yaw_miss = yaw_gap, pk->miss = gap, pk->a = a, pk->b = b, pk->u = u;
  }
}

/* The candidates of level 2 when no point has T, each passed to tri_candidate: the thrust closest to T
 * over K = {(a, b) in S: u in [u_lo, u_hi]}, u = (c - g) / PITCH_U with g = PITCH_A a + PITCH_B b, a strip in
 * (a, b).  Over each connected part of K the thrust is extreme at a corner (strip edge x window edge,
 * strip edge x circle, circle x window edge) or where the outer circle touches a level line of the
 * thrust; the candidates are those in K.  q[2]: the pitch lever g at the window's edges. */
TRI_NOINLINE static void tri_candidates(const tri_alloc *s, const tri_real q[2], tri_pick *pk) {
  const tri_real *A = s->A, rho = s->consts[TRI_ALLOC_RHO], na = s->consts[TRI_ALLOC_MOST_A] / s->f_max, nb = s->consts[TRI_ALLOC_MOST_B] / s->f_max;
  const tri_real edge_c[2] = {s->c_lo, s->c_hi}, edge_s[2] = {s->s_lo, s->s_hi}, radius[2] = {s->f_min, s->f_max};
  int i, j, k;
  for (i = 0; i < 2; ++i) {
    /* the strip edge: g / rho = G */
    const tri_real u = i ? s->u_hi : s->u_lo, g = s->c - A[TRI_A_PITCH_U] * u, G = g / rho;
    for (j = 0; j < 2; ++j) { /* edge i with window edge j, and with circle j */
      const tri_real r = g / q[j], h2 = radius[j] * radius[j] - G * G;
      if (r >= s->f_min - s->tol && r <= s->f_max + s->tol) tri_candidate(s, r * edge_c[j], r * edge_s[j], u, pk);
      if (h2 >= -TRI_C(2.0) * radius[j] * s->tol) {
        const tri_real h = h2 > TRI_C(0.0) ? TRI_SQRT(h2) : TRI_C(0.0);
        for (k = 0; k < 2; ++k) { /* both points, foot -+ h along the edge */
          const tri_real hk = k ? h : -h, a = G * na - hk * nb, b = G * nb + hk * na;
          if (tri_in_window(s, a, b)) tri_candidate(s, a, b, u, pk);
        }
      }
    }
  }
  for (i = 0; i < 2; ++i) {
    for (j = 0; j < 2; ++j) { /* circle i with window edge j */
      const tri_real u = (s->c - radius[i] * q[j]) / A[TRI_A_PITCH_U];
      if (u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(s, radius[i] * edge_c[j], radius[i] * edge_s[j], u, pk);
    }
    { /* both ends of the outer circle's diameter along the thrust's gradient */
      const tri_real a = (i ? TRI_C(1.0) : -TRI_C(1.0)) * s->consts[TRI_ALLOC_GRAD_A], b = (i ? TRI_C(1.0) : -TRI_C(1.0)) * s->consts[TRI_ALLOC_GRAD_B];
      const tri_real u = (s->c - A[TRI_A_PITCH_A] * a - A[TRI_A_PITCH_B] * b) / A[TRI_A_PITCH_U];
      if (tri_in_window(s, a, b) && u >= s->u_lo - s->tol && u <= s->u_hi + s->tol) tri_candidate(s, a, b, u, pk);
    }
  }
}

/* Level 2 by the candidates; where another's thrust is as near, to rounding, a second pass over them for
 * level 3 (rare: only that pass is the extra work). */
static void tri_closest_thrust(const tri_alloc *s, const tri_real q[2], tri_pick *pk) {
  tri_candidates(s, q, pk);
  if (pk->next < TRI_INF && pk->next <= pk->miss + s->tol) {
    pk->next = pk->miss + s->tol, pk->yaw_miss = TRI_INF, pk->level = 3;
    tri_candidates(s, q, pk);
  }
}

/* Whether tri_corner's corner of radius r and front sum u is in K: on the circle u in the box, on the
 * strip the radius in the annulus. */
static int tri_corner_in(const tri_alloc *s, int on_circle, tri_real r, tri_real u) {
  return on_circle ? u >= s->u_lo - s->tol && u <= s->u_hi + s->tol : r >= s->f_min - s->tol && r <= s->f_max + s->tol;
}

/* Level 2 for a T below (most = 0) or above (most = 1) every thrust of the feasible set K, when its
 * closest point is a corner that bounds find without the line or the other candidates; else 0.  In polar
 * form (a, b) = r (cos d, sin d) has g = r q(d), u = (c - r q) / PITCH_U and thrust c / PITCH_U + r mu(d),
 * mu = cos d - q / PITCH_U > 0 (PITCH_U < 0 < q): the thrust grows along every ray of the window.  The strip
 * g in [g_lo, g_hi] = c - PITCH_U [u_lo, u_hi] and the annulus leave a ray r in [max(f_min, g_lo / q),
 * min(f_max, g_hi / q)].  Where one bound is the nearer at every ray (q in [q_min, q_max] over the window),
 * the extreme over the rays' ends, a superset of K, is at an edge of the window: mu is a positive
 * sinusoid, so concave, and mu / q = 1 / (PITCH_A + PITCH_B tan d) - 1 / PITCH_U is monotone; only the outer
 * circle's most thrust can lie inside the window, along the thrust's gradient.  That point, computed as
 * tri_candidates' candidate of the same corner, is K's extreme when it lies in K.  Where the two edges'
 * thrusts are equal to rounding (a window symmetric about the gradient) both are, and level 3 chooses
 * between them, as tri_closest_thrust would.  Sets pk's point and miss. */
static int tri_corner(const tri_alloc *s, const tri_real q[2], tri_real q_min, tri_real q_max, int most,
                      tri_pick *pk) {
  /* sign: the thrust's side of T; the extreme's strip edge u_e and radius R */
  const tri_real *A = s->A, T = pk->T, sign = most ? TRI_C(1.0) : -TRI_C(1.0), u_e = most ? s->u_hi : s->u_lo;
  const tri_real g = s->c - A[TRI_A_PITCH_U] * u_e, R = most ? s->f_max : s->f_min;
  const tri_real edge_c[2] = {s->c_lo, s->c_hi}, edge_s[2] = {s->s_lo, s->s_hi};
  tri_real r[2], u[2], t[2], gap;
  int on_circle, j;
  /* the strip's edge is the nearer bound at every ray: g_hi <= f_max q_min (most), g_lo >= f_min q_max */
  if (sign * g <= sign * R * (most ? q_min : q_max)) {
    r[0] = g / q[0], r[1] = g / q[1], u[0] = u[1] = u_e;
    on_circle = 0;
  } else if (sign * g >= sign * R * (most ? q_max : q_min)) { /* the circle is */
    if (most) { /* the outer circle's most thrust, along the gradient, when it is in the window */
      const tri_real a = -s->consts[TRI_ALLOC_GRAD_A], b = -s->consts[TRI_ALLOC_GRAD_B],
                     ug = (s->c - A[TRI_A_PITCH_A] * a - A[TRI_A_PITCH_B] * b) / A[TRI_A_PITCH_U];
      if (tri_in_window(s, a, b)) {
        if (!(ug >= s->u_lo - s->tol && ug <= s->u_hi + s->tol && T > ug + a + s->tol)) return 0;
        pk->miss = T - ug - a, pk->a = a, pk->b = b, pk->u = ug;
        return 1;
      }
    }
    r[0] = r[1] = R, u[0] = (s->c - R * q[0]) / A[TRI_A_PITCH_U], u[1] = (s->c - R * q[1]) / A[TRI_A_PITCH_U];
    on_circle = 1;
  } else {
    return 0;
  }
  t[0] = u[0] + r[0] * s->c_lo, t[1] = u[1] + r[1] * s->c_hi;
  j = sign * (t[1] - t[0]) > TRI_C(0.0); /* the edge of the extreme thrust */
  /* both are, to rounding, and in K: level 3 chooses (a window of one angle has one corner, whose edges tie) */
  if (s->lo < s->hi && TRI_FABS(t[1] - t[0]) <= s->tol && tri_corner_in(s, on_circle, r[1 - j], u[1 - j]) &&
      tri_yaw_miss(s, pk, r[1 - j] * edge_c[1 - j], r[1 - j] * edge_s[1 - j], u[1 - j]) <
          tri_yaw_miss(s, pk, r[j] * edge_c[j], r[j] * edge_s[j], u[j]))
    j = 1 - j;
  if (!tri_corner_in(s, on_circle, r[j], u[j])) return 0;
  gap = sign * (T - t[j]);
  if (!(gap > s->tol)) return 0;
  pk->miss = gap, pk->a = r[j] * edge_c[j], pk->b = r[j] * edge_s[j], pk->u = u[j];
  return 1;
}

/* The saturating allocation (documented at tri_controller_step) of the demand (T, tau) over the
 * window and the motor box of *s: lexicographically optimal over (f1, f2, f3, delta), roll-pitch
 * first (scaled by the largest lambda in [0, 1]), then thrust, then yaw.  Bounded work: level 1 in
 * closed form, level 2 at a corner found by bounds, on one line, or at 18 candidates, level 3 on
 * the line or between points of level 2 that are equally good (to rounding).  Out: the command, its side force f3 sin(delta), thrust f1 + f2 + f3 cos(delta) and
 * (cos, sin) of delta.  Returns the TRI_SAT_* bits: exactly what was given up (beyond rounding, tol),
 * and which limits hold. */
static int tri_saturate(tri_alloc *s, tri_real T, const tri_real tau[3], tri_real f[3], tri_real *delta,
                        tri_real *side_force, tri_real *thrust, tri_real servo_cs[2]) {
  const tri_real *A = s->A, *consts = s->consts, yaw1 = consts[TRI_ALLOC_YAW1];
  tri_real v1, x, q[2], q_min, q_max, m0, M0, kappa, lambda = TRI_C(1.0), u, a, b, v, miss = TRI_C(0.0);
  int flags = 0, n = 0, i, most, pinned = 0; /* pinned: 1, 2 if the pitch torque is at its least, most */
  /* Level 1: u in [2 f_min + x, 2 f_max - x] with x = lambda |v1|, and PITCH_U u + g = lambda tau_theta
     for some g = PITCH_A a + PITCH_B b over S, whose range is [f_min q_min, f_max q_max] with the pitch
     lever q over the window in [q_min, q_max] (positive, concave: its minimum at an edge). */
  v1 = tau[0] / A[TRI_A_ROLL_V];
  q[0] = A[TRI_A_PITCH_A] * s->c_lo + A[TRI_A_PITCH_B] * s->s_lo;
  q[1] = A[TRI_A_PITCH_A] * s->c_hi + A[TRI_A_PITCH_B] * s->s_hi;
  q_min = q[0] < q[1] ? q[0] : q[1];
  most = s->lo <= consts[TRI_ALLOC_MOST_DELTA] && consts[TRI_ALLOC_MOST_DELTA] <= s->hi; /* the lever's maximum in the window */
  q_max = most ? consts[TRI_ALLOC_RHO] : (q[0] > q[1] ? q[0] : q[1]);
  m0 = TRI_C(2.0) * A[TRI_A_PITCH_U] * s->f_max; /* PITCH_U < 0: PITCH_U u over [2 f_min, 2 f_max] is [m0, M0] */
  M0 = TRI_C(2.0) * A[TRI_A_PITCH_U] * s->f_min;
  kappa = -A[TRI_A_PITCH_U] * TRI_FABS(v1);
  /* lambda (tau_theta - kappa) >= f_min q_min + m0, lambda (tau_theta + kappa) <= f_max q_max + M0,
     lambda |v1| <= f_max - f_min; each holds at lambda = 0 (tri_controller_init's rule on f_min) */
  if (TRI_FABS(v1) > s->f_max - s->f_min) lambda = (s->f_max - s->f_min) / TRI_FABS(v1);
  if (lambda * (tau[1] - kappa) < s->f_min * q_min + m0)
    lambda = (s->f_min * q_min + m0) / (tau[1] - kappa), pinned = 1;
  if (lambda * (tau[1] + kappa) > s->f_max * q_max + M0)
    lambda = (s->f_max * q_max + M0) / (tau[1] + kappa), pinned = 2;
  if (lambda < TRI_C(0.0)) lambda = TRI_C(0.0);
  if (lambda < TRI_C(1.0)) flags |= TRI_SAT_ROLL_PITCH;
  v = lambda * v1;
  x = TRI_FABS(v);
  s->u_lo = TRI_C(2.0) * s->f_min + x, s->u_hi = TRI_C(2.0) * s->f_max - x, s->c = lambda * tau[1];
  if (pinned) {
    /* The pitch torque at its least (f_min q_min) or most (f_max q_max): the tail thrust is f_min or f_max
       along the direction of the extreme lever, which fixes the thrust and the yaw.  Taken as that point,
       not as a tangency of the candidates below, where it is known only to sqrt(rounding).  Where both
       edges' levers are extreme (equal to rounding: a window centred on the lever's maximum, as the slew
       window after a step at the most pitch torque is), two points are left and levels 2 and 3 choose. */
    const int low = pinned == 1;
    const tri_real R = low ? s->f_min : s->f_max;
    u = low ? s->u_hi : s->u_lo;
    if (!low && most) {
      a = consts[TRI_ALLOC_MOST_A], b = consts[TRI_ALLOC_MOST_B];
    } else {
      int at_lo = low ? q[0] <= q[1] : q[0] >= q[1];
      if (TRI_FABS(q[0] - q[1]) <= TRI_ALLOC_TOL * consts[TRI_ALLOC_RHO]) {
        const tri_real t_lo = TRI_FABS(u + R * s->c_lo - T), t_hi = TRI_FABS(u + R * s->c_hi - T);
        const tri_real y_lo =
            TRI_FABS(A[TRI_A_YAW_U] * u + R * (A[TRI_A_YAW_A] * s->c_lo + A[TRI_A_YAW_B] * s->s_lo) - tau[2]);
        const tri_real y_hi =
            TRI_FABS(A[TRI_A_YAW_U] * u + R * (A[TRI_A_YAW_A] * s->c_hi + A[TRI_A_YAW_B] * s->s_hi) - tau[2]);
        at_lo = TRI_FABS(t_lo - t_hi) > s->tol ? t_lo < t_hi : y_lo <= y_hi;
      }
      a = R * (at_lo ? s->c_lo : s->c_hi), b = R * (at_lo ? s->s_lo : s->s_hi);
    }
    miss = TRI_FABS(u + a - T);
  } else {
    /* Level 2: T itself, if its line meets the feasible set; it does not if a0 < 0, as T is then below
       c / PITCH_U, the thrust at the apex of the window's cone and the least in it (tri_corner).  (The
       line would meet the window's edges behind the apex, which for a window of one angle are a line:
       a tail thrust reversed.) */
    const tri_real a0 = (s->c - A[TRI_A_PITCH_U] * T) / consts[TRI_ALLOC_DET];
    tri_real iv[4];
    if (a0 >= TRI_C(0.0)) n = tri_thrust_line(s, T, a0, iv);
    if (n > 0) {
      /* Level 3 then moves along that line, where the yaw is linear in b: the b closest to the demand's. */
      const tri_real want = (tau[2] - A[TRI_A_YAW_U] * (T - a0) - A[TRI_A_YAW_A] * a0) / yaw1;
      tri_real gap = TRI_INF;
      b = want;
      for (i = 0; i < n; ++i) {
        const tri_real bi = want < iv[2 * i] ? iv[2 * i] : (want > iv[2 * i + 1] ? iv[2 * i + 1] : want);
        if (TRI_FABS(bi - want) < gap) gap = TRI_FABS(bi - want), b = bi;
      }
      if (gap > s->tol) flags |= TRI_SAT_YAW;
      a = a0 + consts[TRI_ALLOC_A1] * b, u = T - a;
    } else {
      /* Else the closest point to T: as the thrust varies along every edge of the feasible set, a
         single one, which fixes the yaw too, but where two are equally close (tri_pick); a corner the
         bounds find, or the closest candidate. */
      /* (a, b, u) = (0, 0, 2 f_min) is kept if there is no candidate: rounding only */
      tri_pick pk = {T, tau[2], TRI_INF, TRI_INF, TRI_INF, TRI_C(0.0), TRI_C(0.0), TRI_C(2.0) * s->f_min, 2};
      if (!tri_corner(s, q, q_min, q_max, 0, &pk) && (a0 < TRI_C(0.0) || !tri_corner(s, q, q_min, q_max, 1, &pk)))
        tri_closest_thrust(s, q, &pk);
      miss = pk.miss, a = pk.a, b = pk.b, u = pk.u;
    }
  }
  if (n == 0) { /* a point chosen for its thrust: what it gives up (miss = |u + a - T|) */
    if (miss > s->tol) flags |= TRI_SAT_THRUST;
    if (TRI_FABS(A[TRI_A_YAW_U] * u + A[TRI_A_YAW_A] * a + A[TRI_A_YAW_B] * b - tau[2]) > s->tol * yaw1)
      flags |= TRI_SAT_YAW;
  }
  f[0] = TRI_C(0.5) * (u + v);
  f[1] = TRI_C(0.5) * (u - v);
  f[2] = TRI_SQRT(a * a + b * b);
  {
    const tri_real at_min = s->f_min + s->tol, at_max = s->f_max - s->tol;
    for (i = 0; i < 3; ++i) {
      if (f[i] <= at_min) f[i] = s->f_min, flags |= TRI_SAT_MOTOR;
      if (f[i] >= at_max) f[i] = s->f_max, flags |= TRI_SAT_MOTOR;
    }
  }
  /* on an edge of the window, to rounding (as with no tail thrust, where any angle serves), else atan2 */
  if (s->c_lo * b - s->s_lo * a <= s->tol) {
    *delta = s->lo, servo_cs[0] = s->c_lo, servo_cs[1] = s->s_lo, flags |= TRI_SAT_SERVO;
  } else if (a * s->s_hi - b * s->c_hi <= s->tol) {
    *delta = s->hi, servo_cs[0] = s->c_hi, servo_cs[1] = s->s_hi, flags |= TRI_SAT_SERVO;
  } else {
    const tri_real f3 = TRI_SQRT(a * a + b * b);
    *delta = TRI_ATAN2(b, a), servo_cs[0] = a / f3, servo_cs[1] = b / f3;
    /* the slew edges are turned from the last direction, not from delta_last: the angle is kept
       within [lo, hi] exactly whatever rounding the turns accumulate */
    if (*delta < s->lo) *delta = s->lo;
    if (*delta > s->hi) *delta = s->hi;
  }
  *side_force = b;
  *thrust = u + a;
  return flags;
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
  if (!(TRI_C(3.0) * p->f_max / p->m >= TRI_C(1e-12) && TRI_C(3.0) * p->f_max / p->m <= TRI_C(1000000000000000.0))) return TRI_ERR_PARAMS;
  if (!(p->k * TRI_SIN(p->delta_max) < p->l3 * TRI_COS(p->delta_max))) return TRI_ERR_PARAMS;
  if (!(p->f_min / p->f_max * TRI_C(2.0) * p->l * TRI_SIN(p->alpha) <= p->l3 * TRI_COS(p->delta_max) - p->k * TRI_SIN(p->delta_max) && p->f_min / p->f_max * (p->l3 + p->k) <= TRI_C(2.0) * p->l * TRI_SIN(p->alpha))) return TRI_ERR_PARAMS;
  return TRI_OK;
}

/* The first field of *g out of range (documented at tri_controller_init), or TRI_OK. */
static int tri_check_gains(const tri_gains *g) {
  int i;
  for (i = 0; i < 18; ++i) if (!(isfinite(g->K_xi[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->alpha_eta[i] > TRI_C(0.0) && isfinite(g->alpha_eta[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->beta_eta[i] > TRI_C(0.0) && isfinite(g->beta_eta[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->k_s[i] > TRI_C(0.0) && isfinite(g->k_s[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 3; ++i) if (!(g->h_eta[i] >= TRI_C(0.0) && isfinite(g->h_eta[i]))) return TRI_ERR_GAINS;
  if (!(isfinite(g->envelope))) return TRI_ERR_GAINS;
  if (!(isfinite(g->tilt_max))) return TRI_ERR_GAINS;
  for (i = 0; i < 2; ++i) if (!(isfinite(g->thrust_range[i]))) return TRI_ERR_GAINS;
  if (!(isfinite(g->observer))) return TRI_ERR_GAINS;
  for (i = 0; i < 2; ++i) if (!(isfinite(g->innovation_limit[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 4; ++i) if (!(isfinite(g->filter_hz[i]))) return TRI_ERR_GAINS;
  for (i = 0; i < 2; ++i) if (!(isfinite(g->motor_lead[i]))) return TRI_ERR_GAINS;
  if (!(isfinite(g->servo_lag))) return TRI_ERR_GAINS;
  if (!(isfinite(g->tail_side_force))) return TRI_ERR_GAINS;
  if (!(g->envelope == TRI_C(0.0) || g->envelope == TRI_C(1.0))) return TRI_ERR_GAINS;
  if (!(g->tail_side_force == TRI_C(0.0) || g->tail_side_force == TRI_C(1.0))) return TRI_ERR_GAINS;
  if (!(g->tilt_max > TRI_C(0.0) && g->tilt_max < TRI_C(1.5707963267948966))) return TRI_ERR_GAINS;
  if (!(g->thrust_range[0] >= TRI_C(0.001) && g->thrust_range[1] <= TRI_C(1.0) && g->thrust_range[0] < g->thrust_range[1] * TRI_COS(g->tilt_max))) return TRI_ERR_GAINS;
  if (!(g->observer >= TRI_C(0.0) && g->observer <= TRI_C(100.0))) return TRI_ERR_GAINS;
  if (!(g->innovation_limit[0] >= TRI_C(0.01) && g->innovation_limit[0] <= TRI_C(100.0) && g->innovation_limit[1] >= TRI_C(0.01) && g->innovation_limit[1] <= TRI_C(100.0))) return TRI_ERR_GAINS;
  if (!(g->filter_hz[0] >= TRI_C(0.0) && g->filter_hz[0] <= TRI_C(10000.0) && g->filter_hz[1] >= TRI_C(0.0) && g->filter_hz[1] <= TRI_C(10000.0) && g->filter_hz[2] >= TRI_C(0.0) && g->filter_hz[2] <= TRI_C(10000.0) && g->filter_hz[3] >= TRI_C(0.0) && g->filter_hz[3] <= TRI_C(10000.0))) return TRI_ERR_GAINS;
  if (!(g->motor_lead[0] >= TRI_C(0.0) && g->motor_lead[0] <= TRI_C(1.0) && g->motor_lead[1] >= TRI_C(0.0001) && g->motor_lead[1] <= TRI_C(1.0))) return TRI_ERR_GAINS;
  if (!(g->servo_lag >= TRI_C(0.0) && g->servo_lag <= TRI_C(1.0))) return TRI_ERR_GAINS;
  return TRI_OK;
}

int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law) {
  int i, status;
  if (!c || !p || !g) return TRI_ERR_NULL;
  if (law != TRI_LAW_RISE && law != TRI_LAW_PD && law != TRI_LAW_PAPER) return tri_disarm(c, TRI_ERR_ARG);
  {
    /* A build that assumes finite maths by a route the #error above cannot see (-U__FINITE_MATH_ONLY__ with
       -ffast-math, a pragma) folds every step's NaN and Inf tests to "finite": it does not arm.  The
       volatile keeps the NaN unknown to the compiler, and the test is the steps' own. */
    volatile tri_real probe = (tri_real)NAN;
    const tri_real nan_probe = probe;
    if ((TRI_C(0.0) * nan_probe == TRI_C(0.0))) return tri_disarm(c, TRI_ERR_NUMERIC);
  }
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
    c->gains.servo_lag = TRI_C(0.0);
    c->gains.tail_side_force = TRI_C(0.0);
  }
  c->law = law;
  for (i = 0; i < 3; ++i) c->f_last[i] = p->f_min;
  (void)tri_allocation_inverse_body(p, c->A_inv);
  (void)tri_allocation_matrix_body(p, c->A);
  (void)tri_allocation_constants_body(p, c->A, c->alloc);
  (void)tri_envelope_limits_body(p, &c->gains, c->limits);
  return TRI_OK;
}

int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation) {
  int status;
  if (!p || !wrench || !f || !delta || !saturation) return TRI_ERR_NULL;
  status = tri_check_params(p);
  if (status != TRI_OK) return status;
  if (!((TRI_C(0.0) * wrench[0] + TRI_C(0.0) * wrench[1] + TRI_C(0.0) * wrench[2] + TRI_C(0.0) * wrench[3] == TRI_C(0.0)) && delta_lo <= delta_hi)) return TRI_ERR_ARG;
  if (delta_lo < -p->delta_max) delta_lo = -p->delta_max;
  if (delta_hi > p->delta_max) delta_hi = p->delta_max;
  if (delta_lo > delta_hi) return TRI_ERR_ARG;
  if (tri_wrench_inverse_body(p, wrench, f, delta) != TRI_OK) return TRI_ERR_NUMERIC;
  if (tri_within_limits(p, delta_lo, delta_hi, f[2] * TRI_COS(*delta), f, *delta)) {
    *saturation = 0;
  } else {
    tri_alloc s;
    tri_real side_force, thrust, servo_cs[2], A[16], consts[TRI_N_ALLOC];
    const tri_real edges[4] = {TRI_COS(delta_lo), TRI_SIN(delta_lo), TRI_COS(delta_hi), TRI_SIN(delta_hi)};
    (void)tri_allocation_matrix_body(p, A);
    (void)tri_allocation_constants_body(p, A, consts);
    tri_alloc_setup(&s, p, A, consts, delta_lo, delta_hi, edges);
    *saturation = tri_saturate(&s, wrench[0], wrench + 1, f, delta, &side_force, &thrust, servo_cs);
  }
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

tri_real tri_wrap_angle(tri_real angle) {
  if (angle >= TRI_C(3.141592653589793) || angle < -TRI_C(3.141592653589793)) /* the floor only off [-pi, pi) */
    angle -= TRI_C(6.283185307179586) * TRI_FLOOR((angle + TRI_C(3.141592653589793)) / TRI_C(6.283185307179586));
  return angle;
}

/* The measurement the step uses: each field low-passed from the last good step's by backward Euler,
 * x_f += blend (x - x_f) with blend = w dt / (1 + w dt), w = 2 pi filter_hz of the field (stable at any
 * cutoff), the yaw through its difference wrapped to [-pi, pi); a cutoff of 0, or the first step,
 * passes y through. */
static void tri_filter(const tri_controller *c, const tri_measurement *y, tri_real dt, tri_measurement *out) {
  const tri_real two_pi_dt = TRI_C(6.283185307179586) * dt;
  tri_real blend, step;
  if (!c->started) {
    *out = *y;
    return;
  }
  if (c->gains.filter_hz[0] != TRI_C(0.0)) {
    blend = c->gains.filter_hz[0] * two_pi_dt;
    blend = blend / (TRI_C(1.0) + blend);
    step = y->xi[0] - c->y_f.xi[0];
    out->xi[0] = c->y_f.xi[0] + blend * step;
    step = y->xi[1] - c->y_f.xi[1];
    out->xi[1] = c->y_f.xi[1] + blend * step;
    step = y->xi[2] - c->y_f.xi[2];
    out->xi[2] = c->y_f.xi[2] + blend * step;
  } else {
    out->xi[0] = y->xi[0];
    out->xi[1] = y->xi[1];
    out->xi[2] = y->xi[2];
  }
  if (c->gains.filter_hz[1] != TRI_C(0.0)) {
    blend = c->gains.filter_hz[1] * two_pi_dt;
    blend = blend / (TRI_C(1.0) + blend);
    step = y->xi_dot[0] - c->y_f.xi_dot[0];
    out->xi_dot[0] = c->y_f.xi_dot[0] + blend * step;
    step = y->xi_dot[1] - c->y_f.xi_dot[1];
    out->xi_dot[1] = c->y_f.xi_dot[1] + blend * step;
    step = y->xi_dot[2] - c->y_f.xi_dot[2];
    out->xi_dot[2] = c->y_f.xi_dot[2] + blend * step;
  } else {
    out->xi_dot[0] = y->xi_dot[0];
    out->xi_dot[1] = y->xi_dot[1];
    out->xi_dot[2] = y->xi_dot[2];
  }
  if (c->gains.filter_hz[2] != TRI_C(0.0)) {
    blend = c->gains.filter_hz[2] * two_pi_dt;
    blend = blend / (TRI_C(1.0) + blend);
    step = y->eta[0] - c->y_f.eta[0];
    out->eta[0] = c->y_f.eta[0] + blend * step;
    step = y->eta[1] - c->y_f.eta[1];
    out->eta[1] = c->y_f.eta[1] + blend * step;
    step = tri_wrap_angle(y->eta[2] - c->y_f.eta[2]);
    out->eta[2] = c->y_f.eta[2] + blend * step;
  } else {
    out->eta[0] = y->eta[0];
    out->eta[1] = y->eta[1];
    out->eta[2] = y->eta[2];
  }
  if (c->gains.filter_hz[3] != TRI_C(0.0)) {
    blend = c->gains.filter_hz[3] * two_pi_dt;
    blend = blend / (TRI_C(1.0) + blend);
    step = y->omega_body[0] - c->y_f.omega_body[0];
    out->omega_body[0] = c->y_f.omega_body[0] + blend * step;
    step = y->omega_body[1] - c->y_f.omega_body[1];
    out->omega_body[1] = c->y_f.omega_body[1] + blend * step;
    step = y->omega_body[2] - c->y_f.omega_body[2];
    out->omega_body[2] = c->y_f.omega_body[2] + blend * step;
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

/* Whether a saturating allocation's command, side force and thrust are finite: one that overflowed
 * (extreme parameters) is never returned.  The exact inverse's are (tri_controller_update's test). */
static int tri_allocated(const tri_command *cmd, tri_real side_force, tri_real thrust) {
  return TRI_C(0.0) * (cmd->f[0] + cmd->f[1] + cmd->f[2] + cmd->delta + side_force + thrust) == TRI_C(0.0);
}

/* The servo-aware thrusts (servo_lag = tau > 0).  The servo is modelled as a first-order lag of tau
 * behind its command u, no faster than delta_rate_max, from its estimate d0 (the first command at the
 * first step): over the step it moves by (u - d0) (1 - exp(-dt / tau)), or by delta_rate_max dt at
 * most, and its mean angle is u + (d0 - u) tau / dt (1 - exp(-dt / tau)), or d0 + half the step at
 * the rate limit.  The thrusts are allocated again for that mean angle held (a window of one angle)
 * while delta stays commanded for the demand: roll, pitch and thrust come as demanded from where the
 * servo is.  What that gives up of roll-pitch and thrust is flagged, and the motors' limits; the yaw
 * the lagging servo cannot give is not (it would hold the yaw integrator through every turn).
 * Returns the estimate at the end of the step; c keeps only 1 - exp(-dt / tau) for dt.  As dt -> 0 the
 * mean tends to d0 and the step to 0, and a subnormal dt gets that limit (to rounding). */
static tri_real tri_servo_aware(tri_controller *c, tri_real dt, tri_command *cmd, tri_real *side_force,
                                tri_real *thrust) {
  const tri_real tau = c->gains.servo_lag, u = cmd->delta, d0 = c->started ? c->servo_est : u;
  const tri_real most = c->params.delta_rate_max * dt;
  tri_real step, mean;
  /* 1 - exp(-x), x = dt / tau, by expm1: exact for a tiny x, where 1 - exp(-x) rounds to 0 */
  if (dt != c->servo_end[0]) c->servo_end[0] = dt, c->servo_end[1] = -TRI_EXPM1(-dt / tau);
  step = (u - d0) * c->servo_end[1];
  if (TRI_FABS(step) > most) {
    step = step > TRI_C(0.0) ? most : -most;
    mean = d0 + TRI_C(0.5) * step;
  } else {
    /* (1 - exp(-x)) / x, which is 1 in the limit x -> 0 (a subnormal dt; x may underflow to 0) */
    const tri_real x = dt / tau;
    mean = u + (d0 - u) * (x > TRI_C(0.0) ? c->servo_end[1] / x : TRI_C(1.0));
  }
  if (mean != u) { /* else the servo is where it is commanded */
    tri_real edges[4], delta, cs[2];
    tri_alloc s;
    edges[0] = edges[2] = TRI_COS(mean);
    edges[1] = edges[3] = TRI_SIN(mean);
    tri_alloc_setup(&s, &c->params, c->A, c->alloc, mean, mean, edges);
    cmd->saturation |= tri_saturate(&s, cmd->T, cmd->tau, cmd->f, &delta, side_force, thrust, cs) &
                       (TRI_SAT_ROLL_PITCH | TRI_SAT_THRUST | TRI_SAT_MOTOR);
  }
  return d0 + step;
}

/* tri_controller_update on *c's state, the observer's from its start (z, d and est 0, observer_start 1) when
 * fresh; whether every result is finite.  RISE starts on the controller's first step whatever the observer does. */
static int tri_run_update(const tri_controller *c, const tri_measurement *y_f, const tri_reference *r, tri_real dt,
                      int fresh, tri_command *cmd, tri_update *upd) {
  static const tri_real zero[10] = {TRI_C(0.0)};
  const tri_real rise_start = (c->law != TRI_LAW_PD && !c->started) ? TRI_C(1.0) : TRI_C(0.0);
  return tri_controller_update_body(&c->params, &c->gains, y_f, r, c->A_inv, c->limits, c->side_force, c->thrust_last,
                                    c->w, fresh ? zero : c->z, fresh ? zero : c->d, fresh ? zero : c->est, rise_start,
                                    fresh ? TRI_C(1.0) : TRI_C(0.0), dt, cmd, upd) == TRI_OK;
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
       The update tests its results, and the inputs a select or clamp drops (the envelope's
       clamped vertical demand drops xi_d_dddot[2]), for NaN and Inf (a sum of them beyond the
       range, of results near 1e306, counts as an overflow); only when one is not finite are the
       inputs searched for the cause. */
    int finite = tri_run_update(c, &y_f, r, dt, !c->started, cmd, &upd);
    int cause = finite ? TRI_OK : tri_nonfinite_cause(y, r);
    if (cause == TRI_ERR_NUMERIC && c->started) {
      /* An estimate that overflowed (a huge but finite measurement went into it) would refuse every later step,
         since a refused step keeps its state: the observer restarts from this measurement, as on the first step. */
      finite = tri_run_update(c, &y_f, r, dt, 1, cmd, &upd);
      cause = finite ? TRI_OK : TRI_ERR_NUMERIC;
    }
    if (cause == TRI_ERR_MEASUREMENT || cause == TRI_ERR_REFERENCE) return tri_hold(c, cmd, cause);
    if (!(y->eta[1] < TRI_PITCH_LIMIT && y->eta[1] > -TRI_PITCH_LIMIT)) return tri_hold(c, cmd, TRI_ERR_ATTITUDE);
    /* a NaN lift is an overflow (TRI_ERR_NUMERIC below), not a demand for downward thrust */
    if (upd.lift <= TRI_C(0.0)) return tri_hold(c, cmd, TRI_ERR_THRUST);
    if (!finite) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
  }
  {
    /* the servo's travel, and from the second step its slew from the last command */
    const tri_real slew = c->params.delta_rate_max * dt;
    const tri_real *slew_cs = c->slew_cs;
    tri_real lo = -c->params.delta_max, hi = c->params.delta_max, thrust, servo_cs[2], slew_new[3], servo_est;
    if (c->started && c->delta_last - slew > lo) lo = c->delta_last - slew;
    if (c->started && c->delta_last + slew < hi) hi = c->delta_last + slew;
    if (tri_within_limits(&c->params, lo, hi, upd.tail_a, cmd->f, cmd->delta)) {
      cmd->saturation = 0;
      thrust = cmd->T;
      servo_cs[0] = upd.tail_a / cmd->f[2], servo_cs[1] = upd.side_force / cmd->f[2]; /* f3 >= tail_a > 0 */
    } else {
      /* The window's edges: +-delta_max's from init; a slew edge is the last command's direction
         turned by the slew, whose cos and sin are kept for the last dt (a loop's dt rarely changes). */
      tri_alloc s;
      tri_real edges[4], cc, ss, sc, cs;
      if (slew != slew_cs[0]) slew_new[0] = slew, slew_new[1] = TRI_COS(slew), slew_new[2] = TRI_SIN(slew), slew_cs = slew_new;
      cc = c->servo_cs[0] * slew_cs[1], ss = c->servo_cs[1] * slew_cs[2]; /* the turns' products, shared */
      sc = c->servo_cs[1] * slew_cs[1], cs = c->servo_cs[0] * slew_cs[2];
      if (lo == -c->params.delta_max) {
        edges[0] = c->alloc[TRI_ALLOC_COS_MAX], edges[1] = -c->alloc[TRI_ALLOC_SIN_MAX];
      } else {
        edges[0] = cc + ss, edges[1] = sc - cs;
      }
      if (hi == c->params.delta_max) {
        edges[2] = c->alloc[TRI_ALLOC_COS_MAX], edges[3] = c->alloc[TRI_ALLOC_SIN_MAX];
      } else {
        edges[2] = cc - ss, edges[3] = sc + cs;
      }
      tri_alloc_setup(&s, &c->params, c->A, c->alloc, lo, hi, edges);
      cmd->saturation = tri_saturate(&s, cmd->T, cmd->tau, cmd->f, &cmd->delta, &upd.side_force, &thrust, servo_cs);
      if (!tri_allocated(cmd, upd.side_force, thrust)) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
    }
    servo_est = cmd->delta;
    if (c->gains.servo_lag > TRI_C(0.0)) {
      servo_est = tri_servo_aware(c, dt, cmd, &upd.side_force, &thrust);
      if (!tri_allocated(cmd, upd.side_force, thrust)) return tri_hold(c, cmd, TRI_ERR_NUMERIC);
    }
    /* no step fails from here on: *c changes */
    c->thrust_last = thrust;
    c->servo_cs[0] = servo_cs[0], c->servo_cs[1] = servo_cs[1];
    c->servo_est = servo_est;
    if (slew_cs == slew_new) for (i = 0; i < 3; ++i) c->slew_cs[i] = slew_new[i];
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
  for (i = 0; i < 10; ++i) c->est[i] = upd.est_next[i];
  c->y_f = y_f;
  c->delta_last = cmd->delta;
  c->side_force = upd.side_force;
  c->started = 1;
  cmd->status = TRI_OK;
  return TRI_OK;
}
