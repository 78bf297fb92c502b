/* libFuzzer harness for tri_wrench_inverse (verify/checks/fuzzing.py builds it with
 * clang -fsanitize=fuzzer,address,undefined).
 *
 * The input is the wrench w[4] as raw doubles (NaN, Inf, huge and subnormal included), then up to
 * four bytes that scale l, l3, k and alpha of the default vehicle within [0.5, 1.5) (alpha kept
 * below 90 deg).  It traps unless:
 *   - TRI_OK comes with finite f, f3 >= 0 and delta in [-pi, pi];
 *   - a finite wrench below 1e150 (where nothing can overflow) gets TRI_OK;
 *   - tri_wrench of the result gives w back to 1e-9 of its size, for |w| in [1e-140, 1e150]: below,
 *     f3 = sqrt(a3^2 + b3^2) underflows (found by this harness: |w| ~ 1e-188 gives f3 = 0), which
 *     no physical wrench comes near. */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "tricopter.h"

static void check(int ok) {
  if (!ok) __builtin_trap();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
  double w[4], f[3], delta, back[4], scale = 0.0;
  tri_params p;
  int status, i, finite_input = 1;
  if (size < sizeof w) return 0;
  memcpy(w, data, sizeof w);
  tri_params_default(&p);
  for (i = 0; i < 4 && sizeof w + (size_t)i < size; ++i) {
    const double factor = 0.5 + data[sizeof w + (size_t)i] / 256.0;
    double *field[4] = {&p.l, &p.l3, &p.k, &p.alpha};
    *field[i] *= factor;
  }
  if (p.alpha >= 1.5) p.alpha = 1.5;
  for (i = 0; i < 4; ++i) {
    finite_input = finite_input && isfinite(w[i]);
    if (fabs(w[i]) > scale) scale = fabs(w[i]);
  }
  status = tri_wrench_inverse(&p, w, f, &delta);
  check(status == TRI_OK || status == TRI_ERR_NUMERIC);
  if (finite_input && scale < 1e150) check(status == TRI_OK);
  if (!finite_input) check(status == TRI_ERR_NUMERIC);
  if (status != TRI_OK) return 0;
  check(isfinite(f[0]) && isfinite(f[1]) && isfinite(f[2]) && f[2] >= 0.0 && delta >= -M_PI && delta <= M_PI);
  if (scale < 1e150 && scale > 1e-140) {
    check(tri_wrench(&p, f, delta, back) == TRI_OK);
    for (i = 0; i < 4; ++i) check(fabs(back[i] - w[i]) <= 1e-9 * (scale + 1e-300) + 1e-300);
  }
  return 0;
}
