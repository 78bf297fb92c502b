/* Processor-in-the-loop program: runs every public function of generated/ on the input vectors of
 * pil_cases.h (written by verify/checks/embedded.py) and prints each output as the hex bits of its
 * floats, one line per call: "<function> <case> <hex> <hex> ...".  On the Cortex-M4 it also
 * measures each function's stack depth by painting the stack below it ("stack <function> <bytes>"),
 * and calls every public function between two calls of pil_mark, whose executions the QEMU plugin
 * verify/pil/insn_count.c snapshots, printing "cost <function> <case> <status> <saturation>" after
 * each (the host pairs the snapshots with these lines in order).  Built in single precision only. */
#include "tricopter.h"

#include "pil_io.h"
#include "pil_cases.h"

typedef union {
  tri_real value;
  unsigned int bits;
} pil_bits;

static char line[4096];
static int used;

static void put(const char *s) {
  while (*s && used < (int)sizeof line - 1) line[used++] = *s++;
}

static void put_hex(unsigned int u) {
  static const char digits[] = "0123456789abcdef";
  char text[10];
  int i;
  text[0] = ' ';
  for (i = 0; i < 8; ++i) text[1 + i] = digits[(u >> (28 - 4 * i)) & 0xFu];
  text[9] = '\0';
  put(text);
}

static void put_int(long n) {
  char text[24];
  int i = 22;
  text[23] = '\0';
  if (n == 0) text[i--] = '0';
  while (n > 0 && i > 0) {
    text[i--] = (char)('0' + n % 10);
    n /= 10;
  }
  text[i] = ' ';
  put(text + i);
}

static void begin(const char *name, int index) {
  used = 0;
  put(name);
  put_int(index);
}

static void emit(const tri_real *values, int n) {
  int i;
  for (i = 0; i < n; ++i) {
    pil_bits b;
    b.value = values[i];
    put_hex(b.bits);
  }
}

static void end(void) {
  line[used++] = '\n';
  line[used] = '\0';
  pil_write(line);
}

#ifdef __arm__
/* Stack depth of one call: paint PAINT words below the stack pointer, call, and find the deepest
 * word that changed.  Painting and scanning happen inline in the caller's frame (ARM has no red
 * zone below sp), so nothing but the call under test writes there. */
#define PAINT 4096
#define PATTERN 0xA5A5A5A5u
static void report_depth(const char *name, int words) {
  used = 0;
  put("stack ");
  put(name);
  put_int((long)words * 4);
  end();
}
#define MEASURE(name, call)                                  \
  do {                                                       \
    volatile unsigned int *sp_;                              \
    int i_;                                                  \
    __asm__ volatile("mov %0, sp" : "=r"(sp_));              \
    for (i_ = 1; i_ <= PAINT; ++i_) sp_[-i_] = PATTERN;      \
    (void)(call);                                            \
    for (i_ = PAINT; i_ >= 1 && sp_[-i_] == PATTERN; --i_) { \
    }                                                        \
    report_depth(name, i_);                                  \
  } while (0)
#else
#define MEASURE(name, call) ((void)0)
#endif

static void run_model(void) {
  int i;
  for (i = 0; i < PIL_N_MODEL; ++i) {
    const tri_params *p = &MODEL_P[i];
    tri_real out[12], f[3], delta;
    (void)tri_rotation(p, MODEL_ETA[i], out);
    begin("tri_rotation", i); emit(out, 9); end();
    (void)tri_mass_matrix(p, MODEL_ETA[i], out);
    begin("tri_mass_matrix", i); emit(out, 9); end();
    (void)tri_coriolis(p, MODEL_ETA[i], MODEL_ETA_DOT[i], out);
    begin("tri_coriolis", i); emit(out, 9); end();
    (void)tri_wrench(p, MODEL_F[i], MODEL_DELTA[i], out);
    begin("tri_wrench", i); emit(out, 4); end();
    (void)tri_wrench_inverse(p, MODEL_W[i], f, &delta);
    begin("tri_wrench_inverse", i); emit(f, 3); emit(&delta, 1); end();
    (void)tri_dynamics(p, MODEL_X[i], MODEL_F[i], MODEL_DELTA[i], MODEL_TAU_D[i], out);
    begin("tri_dynamics", i); emit(out, 12); end();
    (void)tri_rotor_forces(p, MODEL_F[i], MODEL_DELTA[i], out, out + 3);
    begin("tri_rotor_forces", i); emit(out, 6); end();
    (void)tri_rigid_body(p, MODEL_X[i], MODEL_F[i], MODEL_TAU_D[i], out);
    begin("tri_rigid_body", i); emit(out, 12); end();
  }
}

static void run_controller(void) {
  tri_controller c;
  tri_command cmd;
  int k;
  if (tri_controller_init(&c, &CTRL_P, &CTRL_GAINS, CTRL_LAW) != TRI_OK) {
    pil_write("init failed\n");
    pil_exit(1);
  }
  for (k = 0; k < PIL_N_STEPS; ++k) {
    (void)tri_controller_step(&c, &CTRL_Y[k], &CTRL_R[k], CTRL_DT[k], &cmd);
    begin("tri_controller_step", k);
    PIL_EMIT_COMMAND(cmd);
    end();
  }
}

static void measure_stack(void) {
  tri_real out[12], f[3], delta;
  tri_controller c;
  tri_command cmd;
  int saturation;
  const tri_params *p = &MODEL_P[0];
  (void)out; (void)f; (void)delta; (void)c; (void)cmd; (void)p; (void)saturation;
  MEASURE("tri_rotation", tri_rotation(p, MODEL_ETA[0], out));
  MEASURE("tri_mass_matrix", tri_mass_matrix(p, MODEL_ETA[0], out));
  MEASURE("tri_coriolis", tri_coriolis(p, MODEL_ETA[0], MODEL_ETA_DOT[0], out));
  MEASURE("tri_wrench", tri_wrench(p, MODEL_F[0], MODEL_DELTA[0], out));
  MEASURE("tri_wrench_inverse", tri_wrench_inverse(p, MODEL_W[0], f, &delta));
  MEASURE("tri_dynamics", tri_dynamics(p, MODEL_X[0], MODEL_F[0], MODEL_DELTA[0], MODEL_TAU_D[0], out));
  MEASURE("tri_rotor_forces", tri_rotor_forces(p, MODEL_F[0], MODEL_DELTA[0], out, out + 3));
  MEASURE("tri_rigid_body", tri_rigid_body(p, MODEL_X[0], MODEL_F[0], MODEL_TAU_D[0], out));
  MEASURE("tri_allocate", tri_allocate(&CTRL_P, MODEL_W[0], -CTRL_P.delta_max, CTRL_P.delta_max, f, &delta,
                                       &saturation));
  MEASURE("tri_controller_init", tri_controller_init(&c, &CTRL_P, &CTRL_GAINS, CTRL_LAW));
  MEASURE("tri_controller_step", tri_controller_step(&c, &CTRL_Y[0], &CTRL_R[0], CTRL_DT[0], &cmd));
}

#ifdef __arm__
/* The marker the plugin watches: its first instruction's executions are the snapshots. */
__attribute__((noinline)) void pil_mark(void) { __asm__ volatile("" ::: "memory"); }

static void report_cost(const char *name, int index, int status, int saturation) {
  used = 0;
  put("cost ");
  put(name);
  put_int(index);
  put_int(status);
  put_int(saturation);
  end();
}

/* One measured call: the marker, the call, the marker; then its line, outside the pair. */
#define COST(name, index, status_of_call, saturation)       \
  do {                                                      \
    int status_;                                            \
    pil_mark();                                             \
    status_ = (status_of_call);                             \
    pil_mark();                                             \
    report_cost(name, index, status_, saturation);          \
  } while (0)

static void measure_cost(void) {
  tri_controller saved[COST_N_CONTROLLERS], c;
  tri_command cmd;
  tri_update upd;
  tri_params p;
  tri_gains g;
  tri_real out[16], f[3], delta;
  int i, k, saturation = 0;
  COST("empty", 0, TRI_OK, 0); /* the marker pair's own instructions */
  for (i = 0; i < PIL_N_MODEL; ++i) {
    const tri_params *mp = &MODEL_P[i];
    COST("tri_rotation", i, tri_rotation(mp, MODEL_ETA[i], out), 0);
    COST("tri_mass_matrix", i, tri_mass_matrix(mp, MODEL_ETA[i], out), 0);
    COST("tri_coriolis", i, tri_coriolis(mp, MODEL_ETA[i], MODEL_ETA_DOT[i], out), 0);
    COST("tri_wrench", i, tri_wrench(mp, MODEL_F[i], MODEL_DELTA[i], out), 0);
    COST("tri_wrench_inverse", i, tri_wrench_inverse(mp, MODEL_W[i], f, &delta), 0);
    COST("tri_dynamics", i, tri_dynamics(mp, MODEL_X[i], MODEL_F[i], MODEL_DELTA[i], MODEL_TAU_D[i], out), 0);
    COST("tri_rotor_forces", i, tri_rotor_forces(mp, MODEL_F[i], MODEL_DELTA[i], out, out + 3), 0);
    COST("tri_rigid_body", i, tri_rigid_body(mp, MODEL_X[i], MODEL_F[i], MODEL_TAU_D[i], out), 0);
    COST("tri_allocation_inverse", i, tri_allocation_inverse(mp, out), 0);
    COST("tri_allocation_matrix", i, tri_allocation_matrix(mp, out), 0);
    COST("tri_envelope_limits", i, tri_envelope_limits(mp, &CTRL_GAINS, out), 0);
    COST("tri_controller_init", i, tri_controller_init(&c, mp, &CTRL_GAINS, CTRL_LAW), 0);
  }
  COST("tri_params_default", 0, (tri_params_default(&p), TRI_OK), 0);
  COST("tri_gains_default", 0, (tri_gains_default(&g), TRI_OK), 0);
  for (i = 0; i < COST_N_ALLOCATE; ++i) {
    COST("tri_allocate", i, tri_allocate(&CTRL_P, ALLOC_W[i], ALLOC_LO[i], ALLOC_HI[i], f, &delta, &saturation),
         saturation);
  }
  /* the step from controllers that have flown a few steps (the slew limit and the integrators on), and
     from ones that init refused (every step then returns init's status): embedded.py CONTROLLERS */
  g = CTRL_GAINS;
  g.servo_lag = TRI_C(0.03);
  (void)tri_controller_init(&saved[COST_SCENARIO], &CTRL_P, &CTRL_GAINS, CTRL_LAW);
  (void)tri_controller_init(&saved[COST_PAPER], &CTRL_P, &CTRL_GAINS, TRI_LAW_PAPER);
  (void)tri_controller_init(&saved[COST_SERVO_LAG], &CTRL_P, &g, CTRL_LAW);
  for (k = COST_SCENARIO; k <= COST_SERVO_LAG; ++k)
    for (i = 0; i < 5; ++i) (void)tri_controller_step(&saved[k], &CTRL_Y[0], &CTRL_R[0], CTRL_DT[0], &cmd);
  p = CTRL_P;
  p.m = -p.m;
  (void)tri_controller_init(&saved[COST_PARAMS_REFUSED], &p, &CTRL_GAINS, CTRL_LAW);
  g = CTRL_GAINS;
  g.alpha_eta[0] = -g.alpha_eta[0];
  (void)tri_controller_init(&saved[COST_GAINS_REFUSED], &CTRL_P, &g, CTRL_LAW);
  (void)tri_controller_init(&saved[COST_LAW_REFUSED], &CTRL_P, &CTRL_GAINS, -1);
  for (i = 0; i < COST_N_STEPS; ++i) {
    c = saved[STEP_LAW[i]];
    COST("tri_controller_step", i, tri_controller_step(&c, &STEP_Y[i], &STEP_R[i], STEP_DT[i], &cmd), cmd.saturation);
    c = saved[STEP_LAW[i]];
    COST("tri_controller_update", i,
         tri_controller_update(&c.params, &c.gains, &STEP_Y[i], &STEP_R[i], c.A_inv, c.limits, c.side_force,
                               c.thrust_last, c.w, c.z, c.d, c.est, TRI_C(0.0), TRI_C(0.0), STEP_DT[i], &cmd, &upd), 0);
  }
  c = saved[COST_SCENARIO];
  COST("tri_controller_step", COST_N_STEPS, tri_controller_step(&c, NULL, &STEP_R[0], STEP_DT[0], &cmd), 0);
  /* a flight: the scenario's closed loop replayed, each step on the controller the last one left */
  (void)tri_controller_init(&c, &CTRL_P, &CTRL_GAINS, CTRL_LAW);
  for (i = 0; i < COST_N_FLIGHT; ++i) {
    COST("tri_controller_step", COST_N_STEPS + 1 + i, tri_controller_step(&c, &FLIGHT_Y[i], &FLIGHT_R[i], CTRL_DT[0], &cmd),
         cmd.saturation);
  }
}
#else
static void measure_cost(void) {}
#endif

int main(void) {
  run_model();
  run_controller();
  measure_stack();
  measure_cost();
  pil_write("done\n");
  return 0;
}
