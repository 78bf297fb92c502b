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
  bench_c_controller_step: tri_controller_step on a controller set up with the paper's gains.  The
  measurement is held, so the RISE integrator would integrate a constant error and, after thousands of
  calls, wind up into saturation: each call first restores w (three stores) to its value after the first
  step, so that every call is the same unsaturated step.
#}
{% for array in step_arrays %}
{{ array }}
{% endfor %}
static tri_controller CTL; static tri_command CMD; static tri_measurement Y; static tri_reference R; static tri_real W0[3];
static void step_setup(void) { tri_params p; tri_gains g; memcpy(&p, step_p, sizeof p); memcpy(&g, step_g, sizeof g); memcpy(&Y, step_y, sizeof Y); memcpy(&R, step_r, sizeof R); tri_controller_init(&CTL, &p, &g, TRI_LAW_RISE); tri_controller_step(&CTL, &Y, &R, 0.001, &CMD); memcpy(W0, CTL.w, sizeof W0); }
__attribute__((noinline)) static void bench_c_controller_step(long n) { long i; for (i = 0; i < n; ++i) { Y.eta[0] += 1e-12; CTL.w[0] = W0[0]; CTL.w[1] = W0[1]; CTL.w[2] = W0[2]; tri_controller_step(&CTL, &Y, &R, 0.001, &CMD); sink += CMD.f[0]; } }
static void dump_controller_step(void) { printf(" %.17g\n", CMD.f[0]); }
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
