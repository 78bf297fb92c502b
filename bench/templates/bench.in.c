#define _POSIX_C_SOURCE 199309L
#define M_PI 3.14159265358979323846
#include "tricopter.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

{{ sympy_c }}
static volatile double sink;
static tri_params P;
{% for fn in functions %}
{% for array in fn.input_arrays %}
{{ array }}
{% endfor %}
{% for o in fn.outputs %}
{# a struct output is the struct itself (its ints too); the alternatives write its tri_real members,
   which lead and are contiguous, as a flat array #}
{% if o.struct %}
static {{ o.struct }} out_{{ fn.name }}_{{ o.name }}_s;
#define out_{{ fn.name }}_{{ o.name }} ((double *)&out_{{ fn.name }}_{{ o.name }}_s)
{% else %}
static double out_{{ fn.name }}_{{ o.name }}[{{ o.size }}];
{% endif %}
{% endfor %}
{% endfor %}
{{ p_vec }}
{% for fn in functions %}
__attribute__((noinline)) static void bench_c_{{ fn.name }}(long n) { long i; for (i = 0; i < n; ++i) { {{ fn.perturb }} tri_{{ fn.name }}({{ fn.c_args }}); sink += {{ fn.first_out }}[0]; } }
__attribute__((noinline)) static void bench_sympy_{{ fn.name }}(long n) { long i; for (i = 0; i < n; ++i) { {{ fn.perturb }} sym_{{ fn.name }}(p_vec, {{ fn.flat_args }}); sink += {{ fn.first_out }}[0]; } }
{% if fn.symforce %}
void sf_{{ fn.name }}({{ fn.sf_params }});
__attribute__((noinline)) static void bench_symforce_{{ fn.name }}(long n) { long i; for (i = 0; i < n; ++i) { {{ fn.perturb }} sf_{{ fn.name }}(p_vec, {{ fn.flat_args }}); sink += {{ fn.first_out }}[0]; } }
{% endif %}
static void dump_{{ fn.name }}(void) { int i; {{ fn.dump }} printf("\n"); }
{% endfor %}
{#
  bench_c_<case>: tri_controller_step from a saved controller (init, then steps of the paper's state at
  t = 50 s, one of them saturated) on the case's measurement: every call first restores the controller (a struct copy), so that
  every call is the same step, saturated or not.  bench_c_controller_restore is the copy alone, which
  the benchmark subtracts.  The empty asm keeps the compiler from moving the copy out of the loop.
#}
{% for array in step_arrays %}
{{ array }}
{% endfor %}
static tri_controller CTL, CTL0; static tri_command CMD; static tri_reference R;
{% for case in step_cases %}
static tri_measurement Y_{{ case.name }};
{% endfor %}
static void step_setup(void) {
  tri_params p; tri_gains g; tri_measurement y;
  memcpy(&p, step_p, sizeof p); memcpy(&g, step_g, sizeof g); memcpy(&y, step_y, sizeof y); memcpy(&R, step_r, sizeof R);
{% for case in step_cases %}
  memcpy(&Y_{{ case.name }}, step_y_{{ case.name }}, sizeof y);
{% endfor %}
  tri_controller_init(&CTL0, &p, &g, TRI_LAW_RISE);
  tri_controller_step(&CTL0, &y, &R, 0.001, &CMD);
  /* in flight an earlier saturated step has kept the slew's cos and sin for this dt: take them from one */
  CTL = CTL0;
  tri_controller_step(&CTL, &Y_{{ step_cases[1].name }}, &R, 0.001, &CMD);
  memcpy(CTL0.slew_cs, CTL.slew_cs, sizeof CTL.slew_cs);
}
__attribute__((noinline)) static void bench_c_controller_restore(long n) { long i; for (i = 0; i < n; ++i) { CTL = CTL0; __asm__ volatile("" ::: "memory"); sink += CTL.w[0]; } }
static void dump_controller_restore(void) { printf(" %.17g\n", CTL.w[0]); }
{% for case in step_cases %}
__attribute__((noinline)) static void bench_c_{{ case.name }}(long n) { long i; for (i = 0; i < n; ++i) { CTL = CTL0; __asm__ volatile("" ::: "memory"); tri_controller_step(&CTL, &Y_{{ case.name }}, &R, 0.001, &CMD); sink += CMD.f[0]; } }
static void dump_{{ case.name }}(void) { printf(" %.17g %d %d\n", CMD.f[0], CMD.status, CMD.saturation); }
{% endfor %}
{#
  bench_c_allocate_<case>: tri_allocate of the file's vehicle (P) on the case's demand and window.
#}
static tri_real AF[3], AD; static int AS, AST;
{% for case in allocate_cases %}
{{ case.wrench }}
__attribute__((noinline)) static void bench_c_{{ case.name }}(long n) { long i; for (i = 0; i < n; ++i) { AST = tri_allocate(&P, alloc_w_{{ case.name }}, {{ case.lo }}, {{ case.hi }}, AF, &AD, &AS); __asm__ volatile("" ::: "memory"); sink += AF[0]; } }
static void dump_{{ case.name }}(void) { printf(" %.17g %d %d\n", AF[0], AST, AS); }
{% endfor %}
static const struct { const char *name; void (*run)(long); void (*dump)(void); } BENCH[] = {{ '{' }}{{ table|join(", ") }}{{ '}' }};

static double now(void) { struct timespec t; clock_gettime(CLOCK_MONOTONIC, &t); return t.tv_sec + 1e-9 * t.tv_nsec; }
static int cmp(const void *a, const void *b) { double x = *(const double *)a, y = *(const double *)b; return (x > y) - (x < y); }
int main(int argc, char **argv) {
  /* Repeats interleave the implementations (round robin), so that they share the machine's noise. */
  enum { N = sizeof BENCH / sizeof BENCH[0] };
  long calls = atol(argv[1]); int repeats = atoi(argv[2]); size_t k; int r;
  double *t = malloc(sizeof(double) * (size_t)repeats * N);
  tri_params_default(&P);
  memcpy(p_vec, &P, sizeof P);
  step_setup();
  if (calls == 0) { /* check mode: one call of each, outputs printed */
    for (k = 0; k < N; ++k) { BENCH[k].run(1); printf("%s", BENCH[k].name); BENCH[k].dump(); }
    free(t);
    return 0;
  }
  for (k = 0; k < N; ++k) BENCH[k].run(calls); /* warm-up */
  for (r = 0; r < repeats; ++r) {
    for (k = 0; k < N; ++k) { double t0 = now(); BENCH[k].run(calls); t[k * (size_t)repeats + (size_t)r] = (now() - t0) / (double)calls * 1e9; }
  }
  for (k = 0; k < N; ++k) {
    qsort(t + k * (size_t)repeats, (size_t)repeats, sizeof(double), cmp);
    printf("%s %.2f\n", BENCH[k].name, t[k * (size_t)repeats + (size_t)repeats / 2]);
  }
  free(t);
  return 0;
}
