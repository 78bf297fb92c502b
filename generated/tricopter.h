/*
 * tricopter.h: generated — do not edit.
 * Generator: tririse 0.1.0 (codegen/generate.py); casadi 3.8.2, sympy 1.14.0.
 * Input hash: sha256:8a7bd4e6a180a090d3d48921980112a410f24112293af6372f45379635ddc9cb
 * Regenerate with `tririse generate`; `tririse check` fails when this file is stale.
 * SPDX-License-Identifier: MIT (the generated code may be embedded in any firmware)
 */
/*
 * Three-rotor UAV model (Hao et al., "Modeling and Nonlinear Robust Tracking Control of a
 * Three-Rotor UAV Based on RISE Method").  Conventions: inertial frame z up, body x forward and
 * z up, ZYX Euler angles eta = (phi, theta, psi), R = Rz(psi) Ry(theta) Rx(phi) maps body to
 * inertial; thrust T = f1 + f2 + f3 cos(delta) along +z_B; SI units, angles in radians.
 * Matrices are row-major.  No function allocates or prints; apart from tri_controller_step, which
 * updates the tri_controller it is given, none keeps state, and all are reentrant.
 * tricopter.c refuses to compile under -ffinite-math-only (part of -ffast-math and -Ofast), which
 * would remove its NaN and Inf checks; add -fno-finite-math-only after those flags for that file.
 */
#ifndef TRICOPTER_H
#define TRICOPTER_H

#ifdef __cplusplus
extern "C" {
#endif

/* Define TRI_SINGLE_PRECISION to build the whole library in float.  TRI_C(x) is the literal x in
 * the precision of tri_real (TRI_C(0.5) is 0.5f in float), so that the limits below need no cast. */
#ifdef TRI_SINGLE_PRECISION
typedef float tri_real;
#define TRI_C(x) x##f
#else
typedef double tri_real;
#define TRI_C(x) x
#endif

/* Status returned by every function.  The model functions return TRI_OK or TRI_ERR_NULL, and
 * tri_wrench_inverse also TRI_ERR_NUMERIC; the controller's codes are below, each for one cause. */
enum tri_status {
  TRI_OK = 0,              /* success */
  TRI_ERR_NULL = 1,        /* a pointer argument was NULL; nothing was written */
  TRI_ERR_ARG = 2,         /* tri_controller_init: the law is not an enum tri_law */
  TRI_ERR_PARAMS = 3,      /* a tri_params field is NaN, +-Inf or out of range (see tri_controller_init) */
  TRI_ERR_GAINS = 4,       /* a tri_gains field is NaN, +-Inf or out of range */
  TRI_ERR_DT = 5,          /* dt is not in (0, TRI_DT_MAX], or is NaN */
  TRI_ERR_MEASUREMENT = 6, /* a tri_measurement field is NaN or +-Inf */
  TRI_ERR_REFERENCE = 7,   /* a tri_reference field is NaN or +-Inf */
  TRI_ERR_ATTITUDE = 8,    /* |pitch| >= TRI_PITCH_LIMIT: Phi(eta) of Eq. (8) is (near) singular */
  TRI_ERR_THRUST = 9,      /* envelope off: the position loop demands g + v_z <= 0, zero or downward thrust */
  TRI_ERR_NUMERIC = 10     /* a finite input overflowed inside the step (a result is not finite); from tri_controller_init: this build does not honour NaN (finite maths assumed) */
};

/* Bits of tri_command.saturation: which limit the step's allocation met, and what it gave up.
 * Priority: roll and pitch torque first, then collective thrust, then yaw torque. */
enum tri_saturation {
  TRI_SAT_MOTOR = 1,      /* a motor thrust is at f_min or f_max (so thrust or roll-pitch gave way) */
  TRI_SAT_SERVO = 2,      /* the servo is at +-delta_max or at its slew-rate limit */
  TRI_SAT_THRUST = 4,     /* the collective thrust differs from the demand T */
  TRI_SAT_ROLL_PITCH = 8, /* the roll and pitch torques are scaled down (RISE roll, pitch integrators held) */
  TRI_SAT_YAW = 16        /* the yaw torque differs from the demand (RISE yaw integrator held) */
};

/* Longest controller period tri_controller_step accepts [s]; a longer one means a stalled loop.
 * Every dt in (0, TRI_DT_MAX] is flown, a subnormal one too: each model of dt (the filter, the motor
 * lead, the servo lag, the slew limit) then gives its limit as dt -> 0, to rounding.  Where the FPU flushes
 * subnormals to zero (linking with -ffast-math sets FTZ/DAZ on x86; the FZ bit of an ARM FPSCR), a
 * subnormal dt is 0 and the step refuses it with TRI_ERR_DT, holding the last command. */
#ifndef TRI_DT_MAX
#define TRI_DT_MAX TRI_C(0.1)
#endif
/* |pitch| [rad] (85.0 deg) from which tri_controller_step refuses a measurement. */
#define TRI_PITCH_LIMIT TRI_C(1.4835298641951802)

/* Vehicle parameters, read at run time: changing them needs no regeneration. */
typedef struct tri_params {
  tri_real m; /* [kg] vehicle mass */
  tri_real g; /* [m/s^2] gravitational acceleration */
  tri_real J[3]; /* [kg m^2] principal moments of inertia (Jxx, Jyy, Jzz) about the body axes */
  tri_real l; /* [m] distance of front motors 1 and 2 from the centre of mass */
  tri_real l3; /* [m] distance of the tail motor 3 from the centre of mass */
  tri_real alpha; /* [rad] angle between the line motor1-motor2 and the line motor1-origin */
  tri_real k; /* [m] anti-torque ratio mu_i / f_i of every rotor (Eq. 6) */
  tri_real f_min; /* [N] lowest thrust of each motor (tri_controller_step saturates to it) */
  tri_real f_max; /* [N] highest thrust of each motor */
  tri_real delta_max; /* [rad] servo travel: |delta| <= delta_max, in (0, pi/2) */
  tri_real delta_rate_max; /* [rad/s] servo slew rate: |delta_k - delta_(k-1)| <= delta_rate_max dt */
} tri_params;

/* Layout of the plant state x[TRI_NX] = [xi, xi_dot, eta, omega_body]. */
enum tri_state_layout {
  TRI_X_XI = 0, /* 3 entries [m]: position of the centre of mass in {I} */
  TRI_X_XI_DOT = 3, /* 3 entries [m/s]: velocity in {I} */
  TRI_X_ETA = 6, /* 3 entries [rad]: ZYX Euler angles (phi, theta, psi) */
  TRI_X_OMEGA_BODY = 9, /* 3 entries [rad/s]: angular velocity of {B} relative to {I}, in {B} */
  TRI_NX = 12
};

/* Number of tri_real members of each struct, in declaration order (for flat serialisation). */
enum tri_layout_size {
  TRI_N_PARAMS = 13,
  TRI_N_GAINS = 45,
  TRI_N_REFERENCE = 14,
  TRI_N_COMMAND = 26
};

/* Controller gains (Eqs. 29-39), read at run time. */
typedef struct tri_gains {
  tri_real K_xi[18]; /* [1/s^2 | 1/s] outer-loop gain K_xi of Eq. (29), 3x6 row-major, acting on [e_xi, e_xi_dot] */
  tri_real alpha_eta[3]; /* [1/s] alpha_eta of Eq. (30), one per Euler angle */
  tri_real beta_eta[3]; /* [1/s] beta_eta of Eq. (31) */
  tri_real k_s[3]; /* [1/s] the paper's g_eta of Eq. (39), renamed because g is gravity */
  tri_real h_eta[3]; /* [rad/s^3] h_eta of Eq. (39), the gain of the integral of sign(s) */
  tri_real envelope; /* [-] 1: the demand of Eq. (29) is projected onto the thrust and tilt envelope before Eq. (24); 0: Eq. (24) on the raw demand, as in the paper */
  tri_real tilt_max; /* [rad] largest tilt of the commanded thrust axis from the vertical, in (0, pi/2) */
  tri_real thrust_range[2]; /* [-] collective thrust (T_min, T_max) as fractions of 3 f_max: vertical acceleration stays within [T_min / m, T_max cos(tilt_max) / m], so full tilt is always within T_max */
  tri_real observer; /* [rad/s] bandwidth omega_o of the model-based estimate of position, velocity, disturbance and the tail's side force (derive.observer: a triple pole at -omega_o), which the outer loop uses in place of the measured xi, xi_dot; 0 switches it off (Eq. 29 on the measurement, as printed) */
  tri_real innovation_limit[2]; /* [m | m/s] the observer's position and velocity innovations xi - p, xi_dot - z are clamped to +- these before its low-pass, so that one wild sample (a motion-capture glitch) moves the estimate by at most the low-pass's step times the limit */
  tri_real filter_hz[4]; /* [Hz] cutoff of the first-order low-pass on each measurement field (xi, xi_dot, eta, omega_body) before the step uses it; 0 passes that field through */
  tri_real motor_lead[2]; /* [s] (tau_m, tau_f): each motor command is led by (tau_m s + 1) / (tau_f s + 1), so a first-order motor of time constant tau_m responds as one of tau_f; tau_m = 0 switches it off */
  tri_real servo_lag; /* [s] time constant of the tail servo, modelled as a first-order lag behind its command no faster than delta_rate_max: the thrusts are allocated for its estimated angle; 0 takes the servo as instantaneous */
  tri_real tail_side_force; /* [-] 1: the outer loop inverts the tail's side force b3 = f3 sin(delta) of the previous command (the reference roll turns by asin(b3 / |F|), an angle the envelope reserves within tilt_max); 0: Eq. (24) as printed, the side force left to the position loop */
} tri_gains;

/* What the controller measures: the plant state, laid out as x[TRI_NX]. */
typedef struct tri_measurement {
  tri_real xi[3]; /* [m] position of the centre of mass in {I} */
  tri_real xi_dot[3]; /* [m/s] velocity in {I} */
  tri_real eta[3]; /* [rad] ZYX Euler angles (phi, theta, psi) */
  tri_real omega_body[3]; /* [rad/s] angular velocity of {B} relative to {I}, in {B} */
} tri_measurement;

/* Position and yaw reference with the derivatives the controller uses. */
typedef struct tri_reference {
  tri_real xi_d[3]; /* [m] reference position in {I} */
  tri_real xi_d_dot[3]; /* [m/s] its first time derivative */
  tri_real xi_d_ddot[3]; /* [m/s^2] its second time derivative (feedforward of Eq. 29) */
  tri_real xi_d_dddot[3]; /* [m/s^3] its third time derivative (enters the reference attitude rates) */
  tri_real psi_d; /* [rad] reference yaw */
  tri_real psi_d_dot; /* [rad/s] reference yaw rate */
} tri_reference;

/* Output of one controller step.  f and delta are the actuator command, within the limits of
 * tri_params; the other members are the step's demands and errors (all 0 when status != TRI_OK). */
typedef struct tri_command {
  tri_real f[3]; /* [N] rotor thrusts f1, f2, f3 */
  tri_real delta; /* [rad] tail servo angle */
  tri_real T; /* [N] thrust demand along +z_B, Eq. (24) */
  tri_real tau[3]; /* [N m] body torque demand, Eq. (15) */
  tri_real eta_d[3]; /* [rad] reference attitude (phi_d, theta_d from Eq. 24, psi_d) */
  tri_real eta_d_dot[3]; /* [rad/s] reference attitude rates */
  tri_real e[3]; /* [rad] attitude error eta - eta_d, yaw wrapped to (-pi, pi], Eq. (18) */
  tri_real s[3]; /* [rad/s] filtered attitude error, Eq. (30) */
  tri_real u[3]; /* [rad/s^2] eta_ddot demand of the inner loop, Eq. (39) */
  tri_real d_hat[3]; /* [m/s^2] the observer's estimate of the unmodelled acceleration in {I} (0 when it is off) */
  int status;     /* enum tri_status of the step */
  int saturation; /* enum tri_saturation bits; 0 when no limit was met */
} tri_command;

/* What tri_controller_update returns besides the command. */
typedef struct tri_update {
  tri_real tail_a; /* [N] a3 = f3 cos(delta), the tail thrust along +z_B; delta is valid if a3 > 0 */
  tri_real side_force; /* [N] b3 = f3 sin(delta), the tail's lateral thrust along -y_B, of this command */
  tri_real w_now[3]; /* [rad/s^2] RISE integrator state of this step (the initial one on the first step) */
  tri_real w_next[3]; /* [rad/s^2] RISE integrator state for the next step, w_now + dt w_dot */
  tri_real lift; /* [m/s^2] v_z + g after the envelope, the vertical acceleration the thrust must supply; (24) holds for lift > 0 */
  tri_real z_next[3]; /* [m/s] observer velocity estimate for the next step, before its thrust is known */
  tri_real d_next[3]; /* [m/s^2] observer disturbance estimate for the next step */
  tri_real est_next[10]; /* [m | m/s | N] the observer's other states for the next step, laid out as ESTIMATE_FIELDS */
} tri_update;

/* Inner-loop law. */
enum tri_law {
  TRI_LAW_RISE = 0,  /* Eq. (39) in integral form: u = -(k_s+1) s + w, w' = -(k_s+1) beta_eta s - h_eta sign(s) */
  TRI_LAW_PD = 1,    /* baseline without the integral: u = -(k_s+1) s */
  TRI_LAW_PAPER = 2  /* the paper's controller exactly: LAW_RISE with the envelope, observer, filter and motor lead off */
};

/* Controller: a copy of the parameters and gains, and the RISE and observer states.  Set up with
 * tri_controller_init; plain data, so it may live anywhere and be copied. */
typedef struct tri_controller {
  tri_params params;
  tri_gains gains;  /* as given, but with the extensions off (airframes.tricopter.tables.PAPER_OFF) for TRI_LAW_PAPER */
  int law;          /* enum tri_law */
  int status;       /* TRI_OK, or the tri_controller_init failure every step then returns */
  int started;      /* 0 until the first good step */
  tri_real w[3];    /* [rad/s^2] RISE integrator state, (k_s+1) s(0) - int of the sign terms; 0 (PD) */
  tri_real z[3];    /* [m/s] observer velocity estimate, without the last command's acceleration */
  tri_real d[3];    /* [m/s^2] observer estimate of the unmodelled acceleration */
  tri_real est[10];  /* the observer's other states (position estimate, low-passed innovations, side force),
                      laid out as airframes.tricopter.tables.ESTIMATE_FIELDS */
  tri_real side_force;  /* [N] b3 = f3 sin(delta) of the previous allocation, before the motor lead (the force
                          the led motor delivers): the acceleration estimates and the side force's inversion */
  tri_real thrust_last; /* [N] f1 + f2 + f3 cos(delta) of the previous command, for the observer */
  tri_real A_inv[16];   /* tri_allocation_inverse of params, computed once */
  tri_real A[16];       /* tri_allocation_matrix of params, computed once */
  tri_real alloc[11];    /* the saturating allocation's constants of params, computed once */
  tri_real limits[3];   /* tri_envelope_limits of gains, computed once */
  tri_measurement y_f; /* the low-passed measurement of the last good step (filter_hz) */
  tri_real q[3];       /* [N] the motor lead's low-passed thrusts (motor_lead) */
  tri_real f_last[3];  /* [N] the last good command, held when a step fails */
  tri_real delta_last; /* [rad] its servo angle: the start of the slew-rate limit */
  tri_real servo_cs[2]; /* cos, sin of delta_last */
  tri_real slew_cs[3];  /* [rad] delta_rate_max dt of the last saturated step, its cos and sin */
  tri_real servo_est;   /* [rad] the servo's estimated angle at the end of the last good step (servo_lag) */
  tri_real servo_end[2]; /* [s] dt of the last step with servo_lag, and 1 - exp(-dt / servo_lag) */
} tri_controller;

/* Fill *g with the default gains: the paper's (scenarios/paper.toml) and the extensions on (envelope
 * with tilt_max 40 deg and thrust 0.15..0.9 of 3 f_max, observer at 4 rad/s,
 * measurement filter at 0, 0, 30, 15 Hz, motor lead 0.03, 0.005 s; the servo-aware allocation off, servo_lag 0 s).
 * A user who sets only the paper's gains keeps these. */
void tri_gains_default(tri_gains *g);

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
 *   out wrench[4] [N, N m] thrust along +z_B and body torque
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_wrench(const tri_params *p, const tri_real f[3], tri_real delta, tri_real wrench[4]);

/* Eq. (3), inverted exactly: w = [T, tau_phi, tau_theta, tau_psi] -> rotor thrusts and servo angle.
 *   in  wrench[4] [N, N m] thrust along +z_B and body torque
 *   out f[3] [N] rotor thrusts f1, f2, f3
 *   out delta [rad] tail servo angle
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL, or TRI_ERR_NUMERIC if an input it reads is NaN or
 * infinite or a result is not finite (an input so large that it overflows). */
int tri_wrench_inverse(const tri_params *p, const tri_real wrench[4], tri_real f[3], tri_real *delta);

/* Eqs. (1), (3), (8): 6-DOF plant x_dot = f(x, f, delta, tau_d).
 *   in  x[12] [SI] state [xi, xi_dot, eta, omega_body]
 *   in  f[3] [N] rotor thrusts f1, f2, f3
 *   in  delta [rad] tail servo angle
 *   in  tau_d[3] [N m] disturbance torque in {B}
 *   out xdot[12] [SI] state derivative
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_dynamics(const tri_params *p, const tri_real x[12], const tri_real f[3], tri_real delta, const tri_real tau_d[3], tri_real xdot[12]);

/* Eq. (3), as vectors: rotor thrusts and servo angle -> body force F_B (with the tail's side force) and torque.
 *   in  f[3] [N] rotor thrusts f1, f2, f3
 *   in  delta [rad] tail servo angle
 *   out F_B[3] [N] rotor force in {B}
 *   out tau_B[3] [N m] rotor torque in {B}
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_rotor_forces(const tri_params *p, const tri_real f[3], tri_real delta, tri_real F_B[3], tri_real tau_B[3]);

/* Eqs. (1), (8): rigid body x_dot = f(x, F_B, tau_B) under a body wrench.
 *   in  x[12] [SI] state [xi, xi_dot, eta, omega_body]
 *   in  F_B[3] [N] body force in {B}
 *   in  tau_B[3] [N m] body torque in {B}
 *   out xdot[12] [SI] state derivative
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_rigid_body(const tri_params *p, const tri_real x[12], const tri_real F_B[3], const tri_real tau_B[3], tri_real xdot[12]);

/* Eq. (3) inverted, linear part: the matrix A^-1 with (f1, f2, f3 cos(delta), f3 sin(delta)) = A^-1 (T, tau); tri_controller_init computes it once.
 *   out A_inv[16] [1, 1/m] row-major 4x4
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_allocation_inverse(const tri_params *p, tri_real A_inv[16]);

/* Eq. (3), linear part: the matrix A with (T, tau) = A (f1, f2, f3 cos(delta), f3 sin(delta)); tri_controller_init computes it once for the saturating allocation.
 *   out A[16] [1, m] row-major 4x4
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_allocation_matrix(const tri_params *p, tri_real A[16]);

/* Not in the paper: the thrust and tilt envelope (derive/envelope.py): the vertical acceleration range and tan(tilt_max) of the thrust and tilt envelope; tri_controller_init computes them once.
 *   in  *gains (tri_gains) controller gains
 *   out limits[3] [m/s^2, m/s^2, -] (c_lo, c_top, tan(tilt_max))
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL. */
int tri_envelope_limits(const tri_params *p, const tri_gains *gains, tri_real limits[3]);

/* Eqs. (29), (24), d(24)/dt, (18), (30), (39), (15), (3) inverted: one controller step before saturation: disturbance observer, outer loop, envelope, reference attitude and rates, filtered error, RISE law, feedback-linearising torque, exact inverse allocation, and the next RISE and observer states.
 *   in  *gains (tri_gains) controller gains
 *   in  *y (tri_measurement) measured state (xi, xi_dot, eta, omega_body)
 *   in  *r (tri_reference) position and yaw reference with derivatives
 *   in  A_inv[16] [1, 1/m] tri_allocation_inverse of the parameters
 *   in  limits[3] [m/s^2, m/s^2, -] tri_envelope_limits of the gains
 *   in  side_force [N] the tail's lateral thrust b3 = f3 sin(delta) along -y_B, of the previous step (0 at the first)
 *   in  thrust_prev [N] collective thrust f1 + f2 + f3 cos(delta) of the previous command
 *   in  w[3] [rad/s^2] RISE integrator state (0 for the PD law)
 *   in  z[3] [m/s] observer velocity estimate (z_next of the previous step; 0 at the first)
 *   in  d[3] [m/s^2] observer disturbance estimate (d_next of the previous step; 0 at the first)
 *   in  est[10] [SI] the observer's other states by airframes.tricopter.tables.ESTIMATE_FIELDS (est_next of the previous step; 0 at the first)
 *   in  rise_start [-] 1 on the first step of the RISE law, with w = 0, which sets w to (k_s + 1) s; else 0
 *   in  observer_start [-] 1 on the first step of any law, which starts the observer at z = xi_dot; else 0
 *   in  dt [s] step period
 *   out *cmd (tri_command) the command before saturation: its tri_real members (status and saturation are not written); delta = arctan(b3 / a3), the branch a3 > 0 of the tail rotor pushing up (tri_wrench_inverse keeps atan2)
 *   out *next (tri_update) what the step needs to saturate, check and advance
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL, or TRI_ERR_NUMERIC if an input it reads is NaN or
 * infinite or a result is not finite (an input so large that it overflows). */
int tri_controller_update(const tri_params *p, const tri_gains *gains, const tri_measurement *y, const tri_reference *r, const tri_real A_inv[16], const tri_real limits[3], tri_real side_force, tri_real thrust_prev, const tri_real w[3], const tri_real z[3], const tri_real d[3], const tri_real est[10], tri_real rise_start, tri_real observer_start, tri_real dt, tri_command *cmd, tri_update *next);

/* Set up *c for law (enum tri_law) with copies of *p and *g, and reset its state.
 * Returns TRI_ERR_NULL if a pointer is NULL (nothing written), else the status it also stores in
 * c->status: TRI_ERR_ARG if law is unknown; TRI_ERR_PARAMS if a parameter is NaN, infinite, not
 * positive (f_min: negative), non-zero of a magnitude outside [1e-15, 1e+15], alpha or delta_max
 * is not in (0, pi/2), or one of these rules fails:
 *   J violates the triangle inequality of a rigid body;
 *   f_max must exceed f_min;
 *   f_max must give the vehicle an acceleration 3 f_max / m within [1e-12, 1e+15] m/s^2;
 *   delta_max k tan(delta_max) must stay below l3, or the tilted tail rotor no longer lifts (derive.allocation.pitch_lever);
 *   f_min is so close to f_max that no thrusts balance the pitch torque at some servo angle (the saturating allocation needs lambda = 0 to fit);
 * TRI_ERR_GAINS if a gain is not
 * finite, alpha_eta, beta_eta or k_s is not positive, h_eta is negative, or one of the extensions' fails its rule:
 *   envelope must be 0 (off) or 1 (on);
 *   tail_side_force must be 0 (off) or 1 (on);
 *   tilt_max must lie strictly between 0 and pi/2 (90 deg);
 *   thrust_range must satisfy 0.001 <= T_min < T_max cos(tilt_max) and T_max <= 1 (fractions of 3 f_max);
 *   observer must lie in [0, 100] rad/s;
 *   innovation_limit must each lie in [0.01, 100] m | m/s;
 *   filter_hz must each lie in [0, 10000] Hz;
 *   motor_lead must be tau_m in [0, 1] s and tau_f in [0.0001, 1] s;
 *   servo_lag must lie in [0, 1] s;
 * TRI_ERR_NUMERIC if this build does not honour NaN (compiled to assume finite maths: the checks of every
 * step would be folded away); else TRI_OK.  TRI_LAW_PAPER sets envelope, observer, filter_hz, motor_lead[0], servo_lag, tail_side_force to 0 (every extension
 * off: the paper's controller).  After a failure the controller is disarmed: every step
 * returns that status with f = 0 and delta = 0. */
int tri_controller_init(tri_controller *c, const tri_params *p, const tri_gains *g, int law);

/* The saturating allocation of tri_controller_step on its own: the wrench = [T, tau_phi,
 * tau_theta, tau_psi] [N, N m] to rotor thrusts f[3] [N] within [f_min, f_max] and a servo angle
 * *delta [rad] within [delta_lo, delta_hi] (cut to +-delta_max): the exact inverse if it fits,
 * else the allocation described at tri_controller_step; *saturation gets the TRI_SAT_* bits.
 * Returns TRI_ERR_NULL, TRI_ERR_PARAMS (the checks of tri_controller_init), TRI_ERR_ARG if wrench is
 * not finite or the servo range is empty, TRI_ERR_NUMERIC if a result is not finite, else TRI_OK. */
int tri_allocate(const tri_params *p, const tri_real wrench[4], tri_real delta_lo, tri_real delta_hi, tri_real f[3],
                 tri_real *delta, int *saturation);

/* One control step of period dt [s]: tri_controller_update with the controller's state, then
 * the saturating allocation, then the state update.
 *
 * Envelope (gains.envelope = 1).  The demand of the outer loop is projected onto collective thrust
 * and tilt limits before Eq. (24): vertical acceleration first, within [T_min / m, T_max
 * cos(tilt_max) / m], then the horizontal demand scaled to the tilt limit.  Any reference is then
 * flown (a descent faster than free fall at the lowest thrust), and TRI_ERR_THRUST is not returned.
 * Observer (gains.observer > 0).  The unmodelled acceleration (wind force, mass error) is estimated
 * from the velocity and the command flown, and removed in the outer loop and in the acceleration
 * estimate of the reference attitude rates, which it would otherwise bias.
 *
 * Saturation.  The servo may move within +-delta_max and delta_rate_max dt of the last command (no
 * slew limit on the first step).  If the exact inverse leaves that window or a motor's [f_min,
 * f_max], the command is the best one within the limits, over all four of f1, f2, f3 and delta, in
 * this order: the roll-pitch torque keeps its direction, scaled by the largest factor in [0, 1]
 * that fits; then the thrust is as close to T as that allows; then the yaw torque as close to its
 * demand as both allow.  The servo angle is chosen for that, not clamped.  Bounded work, no
 * iteration (docs/conventions.md).  cmd->saturation says exactly what was given up (to rounding:
 * 64 epsilon of tri_real times f_max) and which limits the command is on.
 * Anti-windup: the RISE roll and pitch integrators are held while TRI_SAT_ROLL_PITCH is set, the
 * yaw integrator while TRI_SAT_YAW is set.
 *
 * Returns TRI_ERR_NULL if a pointer is NULL (nothing written).  Otherwise writes *cmd, status
 * included, and returns the status: c->status if init failed; TRI_ERR_DT, TRI_ERR_MEASUREMENT,
 * TRI_ERR_REFERENCE, TRI_ERR_ATTITUDE, TRI_ERR_THRUST (envelope off), TRI_ERR_NUMERIC, checked in that order; else
 * TRI_OK.  On any failure *c is unchanged and the command holds the last good (f, delta) (f_min and
 * 0 before the first), so f and delta are always finite and within the limits.  A step whose results
 * overflow from finite inputs is computed again with the observer restarted from this measurement (an
 * estimate that a huge measurement drove out of range would otherwise refuse every later step), and
 * returns TRI_ERR_NUMERIC only if that overflows too. */
int tri_controller_step(tri_controller *c, const tri_measurement *y, const tri_reference *r,
                        tri_real dt, tri_command *cmd);

/* angle [rad] wrapped to [-pi, pi), the yaw wrap of Eq. (18): returned exactly when it is inside, else
 * angle - 2 pi floor((angle + pi) / (2 pi)); NaN stays NaN.  The step's measurement filter wraps the yaw
 * with it; a caller may too (the simulator's error metrics). */
tri_real tri_wrap_angle(tri_real angle);

#ifdef __cplusplus
}
#endif

#endif /* TRICOPTER_H */
