/*
 * tricopter.c: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0, jinja2 3.1.6.
 * Input hash: sha256:793a84f0acdba9bf949aa704b17fadbd9bf961514806a5f59dd088e841b4c08e
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 */
#include "tricopter.h"

#include <math.h>

/* Literals and maths in the precision of tri_real, so float builds do no double arithmetic. */
#ifdef TRI_SINGLE_PRECISION
#define TRI_C(x) x##f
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
#define TRI_C(x) x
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
}

/* Eq. (1): R_inertial_body(eta): maps body vectors to {I}.  CasADi: 35 instructions, 23 operations. */
int tri_rotation(const tri_params *p, const tri_real eta[3], tri_real R[9]) {
  if (!p || !eta || !R) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
    a0 = eta[2];
    a1 = TRI_COS(a0);
    a2 = eta[1];
    a3 = TRI_COS(a2);
    a4 = a1*a3;
    R[0] = a4;
    a4 = eta[0];
    a5 = TRI_SIN(a4);
    a6 = a1*a5;
    a2 = TRI_SIN(a2);
    a7 = a6*a2;
    a4 = TRI_COS(a4);
    a0 = TRI_SIN(a0);
    a8 = a4*a0;
    a7 = a7-a8;
    R[1] = a7;
    a7 = a5*a0;
    a1 = a4*a1;
    a9 = a1*a2;
    a9 = a7+a9;
    R[2] = a9;
    a0 = a3*a0;
    R[3] = a0;
    a7 = a7*a2;
    a1 = a1+a7;
    R[4] = a1;
    a8 = a8*a2;
    a8 = a8-a6;
    R[5] = a8;
    a2 = -a2;
    R[6] = a2;
    a5 = a3*a5;
    R[7] = a5;
    a4 = a4*a3;
    R[8] = a4;
  }
  return TRI_OK;
}

/* Eq. (12): M(eta) = Psi^T J Psi.  CasADi: 42 instructions, 27 operations. */
int tri_mass_matrix(const tri_params *p, const tri_real eta[3], tri_real M[9]) {
  if (!p || !eta || !M) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11;
    a0 = p->J[0];
    M[0] = a0;
    a1 = TRI_C(0.0);
    M[1] = a1;
    a2 = eta[1];
    a3 = TRI_SIN(a2);
    a4 = a0*a3;
    a4 = -a4;
    M[2] = a4;
    M[3] = a1;
    a1 = p->J[1];
    a5 = eta[0];
    a6 = TRI_COS(a5);
    a7 = a6*a6;
    a8 = a1*a7;
    a9 = p->J[2];
    a5 = TRI_SIN(a5);
    a10 = a5*a5;
    a11 = a9*a10;
    a8 = a8+a11;
    M[4] = a8;
    a8 = a1*a6;
    a2 = TRI_COS(a2);
    a8 = a8*a2;
    a8 = a8*a5;
    a6 = a9*a6;
    a6 = a6*a2;
    a6 = a6*a5;
    a8 = a8-a6;
    M[5] = a8;
    M[6] = a4;
    M[7] = a8;
    a3 = a3*a3;
    a0 = a0*a3;
    a2 = a2*a2;
    a1 = a1*a2;
    a1 = a1*a10;
    a0 = a0+a1;
    a9 = a9*a7;
    a9 = a9*a2;
    a0 = a0+a9;
    M[8] = a0;
  }
  return TRI_OK;
}

/* Eq. (13): C(eta, eta_dot) = Psi^T J Psi_dot + Psi^T S(Psi eta_dot) J Psi.  CasADi: 143 instructions, 124 operations. */
int tri_coriolis(const tri_params *p, const tri_real eta[3], const tri_real eta_dot[3], tri_real C[9]) {
  if (!p || !eta || !eta_dot || !C) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21, a22, a23, a24;
    a0 = TRI_C(0.0);
    C[0] = a0;
    a0 = eta_dot[1];
    a1 = p->J[1];
    a2 = a0*a1;
    a3 = eta[0];
    a4 = TRI_COS(a3);
    a5 = a2*a4;
    a3 = TRI_SIN(a3);
    a5 = a5*a3;
    a6 = eta_dot[2];
    a7 = a6*a1;
    a8 = a4*a4;
    a9 = a7*a8;
    a10 = eta[1];
    a11 = TRI_COS(a10);
    a9 = a9*a11;
    a9 = a5-a9;
    a12 = p->J[2];
    a13 = a6*a12;
    a14 = a3*a3;
    a15 = a13*a14;
    a15 = a15*a11;
    a9 = a9-a15;
    a15 = a0*a12;
    a16 = a15*a4;
    a16 = a16*a3;
    a9 = a9-a16;
    C[1] = a9;
    a2 = a2*a14;
    a2 = a2*a11;
    a9 = p->J[0];
    a17 = a0*a9;
    a18 = a17*a11;
    a2 = a2-a18;
    a15 = a15*a8;
    a15 = a15*a11;
    a2 = a2+a15;
    a15 = a11*a11;
    a19 = a13*a15;
    a19 = a19*a4;
    a19 = a19*a3;
    a2 = a2+a19;
    a19 = a7*a15;
    a19 = a19*a4;
    a19 = a19*a3;
    a2 = a2-a19;
    C[2] = a2;
    a6 = a6*a9;
    a9 = a6*a8;
    a9 = a9*a11;
    a6 = a6*a14;
    a6 = a6*a11;
    a2 = a9+a6;
    C[3] = a2;
    a2 = (-TRI_C(2.0));
    a19 = eta_dot[0];
    a20 = a2*a19;
    a21 = a20*a1;
    a21 = a21*a4;
    a21 = a21*a3;
    a22 = a19+a19;
    a23 = a22*a12;
    a23 = a23*a4;
    a23 = a23*a3;
    a21 = a21+a23;
    a23 = a7*a4;
    a23 = a23*a3;
    a10 = TRI_SIN(a10);
    a23 = a23*a10;
    a21 = a21+a23;
    a23 = a13*a4;
    a23 = a23*a3;
    a23 = a23*a10;
    a21 = a21-a23;
    C[4] = a21;
    a21 = a19*a1;
    a23 = a21*a8;
    a23 = a23*a11;
    a19 = a19*a12;
    a24 = a19*a14;
    a24 = a24*a11;
    a23 = a23+a24;
    a21 = a21*a14;
    a21 = a21*a11;
    a23 = a23-a21;
    a19 = a19*a8;
    a19 = a19*a11;
    a23 = a23-a19;
    a7 = a7*a14;
    a7 = a7*a11;
    a7 = a7*a10;
    a7 = a23+a7;
    a13 = a13*a8;
    a13 = a13*a11;
    a13 = a13*a10;
    a7 = a7+a13;
    a16 = a16*a10;
    a7 = a7+a16;
    a9 = a9*a10;
    a7 = a7-a9;
    a6 = a6*a10;
    a7 = a7-a6;
    a5 = a5*a10;
    a7 = a7-a5;
    C[5] = a7;
    a7 = a17*a8;
    a7 = a7*a11;
    a17 = a17*a14;
    a17 = a17*a11;
    a6 = a7+a17;
    a6 = -a6;
    C[6] = a6;
    a23 = a23+a16;
    a23 = a23-a5;
    C[7] = a23;
    a18 = a18*a10;
    a7 = a7*a10;
    a18 = a18+a7;
    a17 = a17*a10;
    a18 = a18+a17;
    a20 = a20*a12;
    a20 = a20*a15;
    a20 = a20*a4;
    a20 = a20*a3;
    a18 = a18+a20;
    a2 = a2*a0;
    a0 = a2*a1;
    a0 = a0*a14;
    a0 = a0*a11;
    a0 = a0*a10;
    a18 = a18+a0;
    a2 = a2*a12;
    a2 = a2*a8;
    a2 = a2*a11;
    a2 = a2*a10;
    a18 = a18+a2;
    a22 = a22*a1;
    a22 = a22*a15;
    a22 = a22*a4;
    a22 = a22*a3;
    a18 = a18+a22;
    C[8] = a18;
  }
  return TRI_OK;
}

/* Eq. (3): rotor thrusts and servo angle -> w = [T, tau_phi, tau_theta, tau_psi].  CasADi: 40 instructions, 28 operations. */
int tri_wrench(const tri_params *p, const tri_real f[3], tri_real delta, tri_real w[4]) {
  if (!p || !f || !w) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9;
    a0 = f[0];
    a1 = f[1];
    a2 = a0+a1;
    a3 = f[2];
    a4 = delta;
    a5 = TRI_COS(a4);
    a6 = a3*a5;
    a2 = a2+a6;
    w[0] = a2;
    a2 = p->l;
    a6 = a0*a2;
    a7 = p->alpha;
    a8 = TRI_COS(a7);
    a9 = a6*a8;
    a2 = a1*a2;
    a8 = a2*a8;
    a9 = a9-a8;
    w[1] = a9;
    a9 = p->l3;
    a9 = a3*a9;
    a8 = a9*a5;
    a7 = TRI_SIN(a7);
    a6 = a6*a7;
    a8 = a8-a6;
    a2 = a2*a7;
    a8 = a8-a2;
    a2 = p->k;
    a3 = a3*a2;
    a4 = TRI_SIN(a4);
    a7 = a3*a4;
    a8 = a8-a7;
    w[2] = a8;
    a3 = a3*a5;
    a0 = a0*a2;
    a1 = a1*a2;
    a0 = a0+a1;
    a3 = a3-a0;
    a9 = a9*a4;
    a3 = a3+a9;
    w[3] = a3;
  }
  return TRI_OK;
}

/* Eq. (3), inverted exactly: w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle.  CasADi: 94 instructions, 81 operations. */
int tri_wrench_inverse(const tri_params *p, const tri_real w[4], tri_real f[3], tri_real *delta) {
  if (!p || !w || !f || !delta) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16, a17, a18, a19, a20, a21;
    a0 = w[1];
    a1 = p->l3;
    a2 = a1*a1;
    a3 = a0*a2;
    a4 = a0+a0;
    a5 = p->k;
    a6 = a5*a5;
    a4 = a4*a6;
    a4 = a3+a4;
    a7 = w[0];
    a8 = p->l;
    a9 = a7*a8;
    a10 = a9*a6;
    a11 = p->alpha;
    a12 = TRI_COS(a11);
    a10 = a10*a12;
    a4 = a4+a10;
    a13 = a9*a2;
    a13 = a13*a12;
    a4 = a4+a13;
    a14 = a0*a8;
    a14 = a14*a1;
    a11 = TRI_SIN(a11);
    a14 = a14*a11;
    a4 = a4+a14;
    a15 = w[3];
    a16 = a15*a5;
    a17 = a16*a8;
    a17 = a17*a12;
    a4 = a4-a17;
    a18 = w[2];
    a19 = a18*a8;
    a19 = a19*a1;
    a19 = a19*a12;
    a4 = a4-a19;
    a20 = a8+a8;
    a21 = a6+a6;
    a2 = a2+a21;
    a21 = a8*a1;
    a21 = a21*a11;
    a2 = a2+a21;
    a20 = a20*a2;
    a20 = a20*a12;
    a4 = a4/a20;
    f[0] = a4;
    a4 = (-TRI_C(2.0));
    a0 = a4*a0;
    a0 = a0*a6;
    a0 = a0-a3;
    a0 = a0+a10;
    a0 = a0+a13;
    a0 = a0-a14;
    a0 = a0-a17;
    a0 = a0-a19;
    a0 = a0/a20;
    f[1] = a0;
    a6 = a7*a6;
    a16 = a6+a16;
    a0 = a18*a1;
    a16 = a16+a0;
    a9 = a9*a1;
    a9 = a9*a11;
    a16 = a16+a9;
    a16 = a16*a16;
    a9 = a15*a1;
    a4 = a4*a18;
    a4 = a4*a5;
    a9 = a9+a4;
    a4 = a7*a5;
    a18 = a4*a1;
    a9 = a9+a18;
    a18 = a15*a8;
    a18 = a18*a11;
    a9 = a9+a18;
    a18 = a4*a8;
    a18 = a18*a11;
    a18 = a9-a18;
    a18 = a18*a18;
    a16 = a16+a18;
    a16 = TRI_SQRT(a16);
    a16 = a16/a2;
    f[2] = a16;
    a4 = a4*a8;
    a4 = a4*a11;
    a9 = a9-a4;
    a15 = a15*a5;
    a6 = a6+a15;
    a6 = a6+a0;
    a7 = a7*a8;
    a7 = a7*a1;
    a7 = a7*a11;
    a6 = a6+a7;
    a9 = TRI_ATAN2(a9,a6);
    *delta = a9;
  }
  return TRI_OK;
}

/* Eqs. (1), (3), (8): 6-DOF plant x_dot = f(x, f, delta, tau_d).  CasADi: 136 instructions, 99 operations. */
int tri_dynamics(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, const tri_real tau_d[3], tri_real xdot[12]) {
  if (!p || !x || !f || !tau_d || !xdot) return TRI_ERR_NULL;
  {
    tri_real a0, a1, a2, a3, a4, a5, a6, a7, a8, a9, a10, a11, a12, a13, a14, a15, a16;
    a0 = x[3];
    xdot[0] = a0;
    a0 = x[4];
    xdot[1] = a0;
    a0 = x[5];
    xdot[2] = a0;
    a0 = x[6];
    a1 = TRI_SIN(a0);
    a2 = x[8];
    a3 = TRI_SIN(a2);
    a4 = a1*a3;
    a0 = TRI_COS(a0);
    a2 = TRI_COS(a2);
    a5 = a0*a2;
    a6 = x[7];
    a7 = TRI_SIN(a6);
    a8 = a5*a7;
    a8 = a4+a8;
    a9 = f[0];
    a10 = f[1];
    a11 = a9+a10;
    a12 = f[2];
    a13 = delta;
    a14 = TRI_COS(a13);
    a15 = a12*a14;
    a11 = a11+a15;
    a8 = a8*a11;
    a2 = a2*a1;
    a15 = a2*a7;
    a3 = a0*a3;
    a15 = a15-a3;
    a15 = a12*a15;
    a13 = TRI_SIN(a13);
    a15 = a15*a13;
    a8 = a8-a15;
    a15 = p->m;
    a8 = a8/a15;
    xdot[3] = a8;
    a3 = a3*a7;
    a3 = a3-a2;
    a3 = a3*a11;
    a4 = a4*a7;
    a5 = a5+a4;
    a5 = a12*a5;
    a5 = a5*a13;
    a3 = a3-a5;
    a3 = a3/a15;
    xdot[4] = a3;
    a11 = a11*a0;
    a6 = TRI_COS(a6);
    a11 = a11*a6;
    a3 = a12*a6;
    a3 = a3*a13;
    a3 = a3*a1;
    a11 = a11-a3;
    a11 = a11/a15;
    a15 = p->g;
    a11 = a11-a15;
    xdot[5] = a11;
    a11 = x[9];
    a15 = x[10];
    a3 = a15*a1;
    a5 = a3*a7;
    a5 = a5/a6;
    a5 = a11+a5;
    a4 = x[11];
    a2 = a4*a0;
    a7 = a2*a7;
    a7 = a7/a6;
    a5 = a5+a7;
    xdot[6] = a5;
    a0 = a15*a0;
    a1 = a4*a1;
    a0 = a0-a1;
    xdot[7] = a0;
    a3 = a3/a6;
    a2 = a2/a6;
    a3 = a3+a2;
    xdot[8] = a3;
    a3 = tau_d[0];
    a2 = p->l;
    a6 = a9*a2;
    a0 = p->alpha;
    a1 = TRI_COS(a0);
    a5 = a6*a1;
    a3 = a3+a5;
    a5 = a15*a4;
    a7 = p->J[1];
    a8 = a5*a7;
    a3 = a3+a8;
    a2 = a10*a2;
    a1 = a2*a1;
    a3 = a3-a1;
    a1 = p->J[2];
    a5 = a5*a1;
    a3 = a3-a5;
    a5 = p->J[0];
    a3 = a3/a5;
    xdot[9] = a3;
    a3 = tau_d[1];
    a8 = p->l3;
    a8 = a12*a8;
    a16 = a8*a14;
    a3 = a3+a16;
    a4 = a11*a4;
    a16 = a4*a1;
    a3 = a3+a16;
    a0 = TRI_SIN(a0);
    a6 = a6*a0;
    a3 = a3-a6;
    a2 = a2*a0;
    a3 = a3-a2;
    a2 = p->k;
    a12 = a12*a2;
    a0 = a12*a13;
    a3 = a3-a0;
    a4 = a4*a5;
    a3 = a3-a4;
    a3 = a3/a7;
    xdot[10] = a3;
    a3 = tau_d[2];
    a9 = a9*a2;
    a3 = a3-a9;
    a10 = a10*a2;
    a3 = a3-a10;
    a12 = a12*a14;
    a3 = a3+a12;
    a8 = a8*a13;
    a3 = a3+a8;
    a11 = a11*a15;
    a5 = a11*a5;
    a3 = a3+a5;
    a11 = a11*a7;
    a3 = a3-a11;
    a3 = a3/a1;
    xdot[11] = a3;
  }
  return TRI_OK;
}
