{{ banner }}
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
{% macro members(fields) %}
{% for f in fields %}
  tri_real {{ f.name }}{% if f.size > 1 %}[{{ f.size }}]{% endif %}; /* [{{ f.unit }}] {{ f.doc }} */
{% endfor %}
{% endmacro %}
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
{% for line in status_enum %}
  {{ line }}
{% endfor %}
};

/* Bits of tri_command.saturation: which limit the step's allocation met, and what it gave up.
 * Priority: roll and pitch torque first, then collective thrust, then yaw torque. */
enum tri_saturation {
{% for line in saturation_enum %}
  {{ line }}
{% endfor %}
};

/* Longest controller period tri_controller_step accepts [s]; a longer one means a stalled loop.
 * Every dt in (0, TRI_DT_MAX] is flown, a subnormal one too: each model of dt (the filter, the motor
 * lead, the servo lag, the slew limit) then gives its limit as dt -> 0, to rounding.  Where the FPU flushes
 * subnormals to zero (linking with -ffast-math sets FTZ/DAZ on x86; the FZ bit of an ARM FPSCR), a
 * subnormal dt is 0 and the step refuses it with TRI_ERR_DT, holding the last command. */
#ifndef TRI_DT_MAX
#define TRI_DT_MAX {{ dt_max }}
#endif
/* |pitch| [rad] ({{ pitch_limit_deg }} deg) from which tri_controller_step refuses a measurement. */
#define TRI_PITCH_LIMIT {{ pitch_limit }}

/* Vehicle parameters, read at run time: changing them needs no regeneration. */
typedef struct tri_params {
{{ members(param_fields) }}} tri_params;

/* Layout of the plant state x[TRI_NX] = [xi, xi_dot, eta, omega_body]. */
enum tri_state_layout {
{% for s in state_fields %}
  TRI_X_{{ s.name }} = {{ s.offset }}, /* {{ s.size }} entries [{{ s.unit }}]: {{ s.doc }} */
{% endfor %}
  TRI_NX = {{ n_state }}
};

/* Number of tri_real members of each struct, in declaration order (for flat serialisation). */
enum tri_layout_size {
{% for name, size in layout_sizes %}
  TRI_N_{{ name }} = {{ size }}{{ "," if not loop.last }}
{% endfor %}
};

/* Controller gains (Eqs. 29-39), read at run time. */
typedef struct tri_gains {
{{ members(gain_fields) }}} tri_gains;

/* What the controller measures: the plant state, laid out as x[TRI_NX]. */
typedef struct tri_measurement {
{{ members(measurement_fields) }}} tri_measurement;

/* Position and yaw reference with the derivatives the controller uses. */
typedef struct tri_reference {
{{ members(reference_fields) }}} tri_reference;

/* Output of one controller step.  f and delta are the actuator command, within the limits of
 * tri_params; the other members are the step's demands and errors (all 0 when status != TRI_OK). */
typedef struct tri_command {
{{ members(command_fields) }}  int status;     /* enum tri_status of the step */
  int saturation; /* enum tri_saturation bits; 0 when no limit was met */
} tri_command;

/* What tri_controller_update returns besides the command. */
typedef struct tri_update {
{{ members(update_fields) }}} tri_update;

/* Inner-loop law. */
enum tri_law {
{% for line in law_enum %}
  {{ line }}
{% endfor %}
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
  tri_real est[{{ n_estimate }}];  /* the observer's other states (position estimate, low-passed innovations, side force),
                      laid out as airframes.tricopter.tables.ESTIMATE_FIELDS */
  tri_real side_force;  /* [N] b3 = f3 sin(delta) of the previous allocation, before the motor lead (the force
                          the led motor delivers): the acceleration estimates and the side force's inversion */
  tri_real thrust_last; /* [N] f1 + f2 + f3 cos(delta) of the previous command, for the observer */
  tri_real A_inv[16];   /* tri_allocation_inverse of params, computed once */
  tri_real A[16];       /* tri_allocation_matrix of params, computed once */
  tri_real alloc[{{ n_allocation_constants }}];    /* the saturating allocation's constants of params, computed once */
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
 * with tilt_max {{ "%.0f"|format(tilt_max_deg) }} deg and thrust {{ thrust_range }} of 3 f_max, observer at {{ observer }} rad/s,
 * measurement filter at {{ filter_hz }} Hz, motor lead {{ motor_lead }} s; the servo-aware allocation off, servo_lag {{ servo_lag }} s).
 * A user who sets only the paper's gains keeps these. */
void tri_gains_default(tri_gains *g);

/* Fill *p with the default vehicle ({{ "%.6g"|format(vehicle.m) }} kg, the paper's unless regenerated from another file). */
void tri_params_default(tri_params *p);

{% for fn in functions if not fn.internal %}
/* {{ fn.eq }}: {{ fn.doc }}.
{% for kind, args in (("in ", fn.inputs), ("out", fn.outputs)) %}
{% for a in args %}
 *   {{ kind }} {% if a.struct %}*{{ a.name }} ({{ a.struct }}){% else %}{{ a.name }}{% if not a.scalar %}[{{ a.size }}]{% endif %} [{{ a.unit }}]{% endif %} {{ a.doc }}
{% endfor %}
{% endfor %}
 * Returns TRI_OK, or TRI_ERR_NULL if a pointer is NULL{% if fn.checked %}, or TRI_ERR_NUMERIC if an input it reads is NaN or
 * infinite or a result is not finite (an input so large that it overflows){% endif %}. */
int {{ fn.name }}({{ fn.c_params }});

{% endfor %}
/* Set up *c for law (enum tri_law) with copies of *p and *g, and reset its state.
 * Returns TRI_ERR_NULL if a pointer is NULL (nothing written), else the status it also stores in
 * c->status: TRI_ERR_ARG if law is unknown; TRI_ERR_PARAMS if a parameter is NaN, infinite, not
 * positive (f_min: negative), non-zero of a magnitude outside [{{ magnitude_min }}, {{ magnitude_max }}], alpha or delta_max
 * is not in (0, pi/2), or one of these rules fails:
{% for r in param_relations %}
 *   {{ r.field }} {{ r.why }};
{% endfor %}
 * TRI_ERR_GAINS if a gain is not
 * finite, alpha_eta, beta_eta or k_s is not positive, h_eta is negative, or one of the extensions' fails its rule:
{% for r in gain_relations %}
 *   {{ r.field }} {{ r.why }};
{% endfor %}
 * TRI_ERR_NUMERIC if this build does not honour NaN (compiled to assume finite maths: the checks of every
 * step would be folded away); else TRI_OK.  TRI_LAW_PAPER sets {{ paper_off_doc }} to 0 (every extension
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
 * {{ allocation_rounding|float|int }} epsilon of tri_real times f_max) and which limits the command is on.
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
