"""No build flag disarms the NaN and Inf checks.  Under -ffast-math, -Ofast or -ffinite-math-only
(gcc and clang, double and float: 12 builds) tricopter.c stops with an #error that names the flag
and the way out; with the way out (-fno-finite-math-only after the flag) the rest of fast-math is kept
and a NaN or Inf measurement and an Inf reference are refused with the last good command held; the
CMake target applies the way out itself; a build that assumes finite maths past the #error (its macro
undefined) does not arm: tri_controller_init probes a NaN."""
import subprocess

import pytest

from tririse.toolchain.tools import find_tool

FLAGS = {"-ffast-math": "-ffast-math (or -Ofast)", "-Ofast": "-ffast-math (or -Ofast)",
         "-ffinite-math-only": "-ffinite-math-only"}
PRECISIONS = {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)}

#: Prints the status and the command (f, delta) of: a good step, then a NaN roll, +Inf and -Inf
#: measurements (x velocity, yaw rate), an Inf reference and NaN vertical jerk, each after a good step.
DRIVER = r"""
#include <math.h>
#include <stdio.h>
#include "tricopter.h"
static tri_controller c;
static void step(const tri_measurement *y, const tri_reference *r) {
  tri_command cmd;
  int status = tri_controller_step(&c, y, r, (tri_real)1e-3, &cmd);
  printf("%d %.9g %.9g %.9g %.9g\n", status, (double)cmd.f[0], (double)cmd.f[1], (double)cmd.f[2], (double)cmd.delta);
}
int main(int argc, char **argv) {
  const tri_measurement good_y = {{1.5, -0.5, 1.5}, {0, 0, 0}, {0.0873, -0.0873, 0.1745}, {0, 0, 0}};
  const tri_reference good_r = {{2, 0, 42}, {0, 0.0628, 0}, {-0.00197, 0, 0}, {0, -6.2e-5, 0}, 0, 0};
  tri_measurement y;
  tri_reference r;
  tri_params p;
  tri_gains g;
  volatile double zero = 0.0 * argc;  /* NaN and Inf made at run time, so no flag can fold them */
  (void)argv;
  tri_params_default(&p);
  tri_gains_default(&g);
  tri_controller_init(&c, &p, &g, TRI_LAW_RISE);
  step(&good_y, &good_r);
  y = good_y, y.eta[0] = (tri_real)(zero / zero), step(&y, &good_r), step(&good_y, &good_r);
  y = good_y, y.xi_dot[0] = (tri_real)(1.0 / zero), step(&y, &good_r), step(&good_y, &good_r);
  y = good_y, y.omega_body[2] = (tri_real)(-1.0 / zero), step(&y, &good_r), step(&good_y, &good_r);
  r = good_r, r.xi_d[1] = (tri_real)(1.0 / zero), step(&good_y, &r), step(&good_y, &good_r);
  r = good_r, r.xi_d_dddot[2] = (tri_real)(zero / zero), step(&good_y, &r);
  return 0;
}
"""


def _status(generated_dir, name):
    import re

    return int(re.search(rf"TRI_{name} = (\d+)", (generated_dir / "tricopter.h").read_text()).group(1))


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("flag", FLAGS)
@pytest.mark.parametrize("compiler", ["gcc", "clang"])
def test_a_finite_math_build_stops_naming_the_flag_and_the_way_out(generated_dir, compiler, flag, precision):
    proc = subprocess.run([find_tool(compiler), flag, *PRECISIONS[precision], f"-I{generated_dir}", "-fsyntax-only",
                           str(generated_dir / "tricopter.c")], capture_output=True, text=True)
    assert proc.returncode != 0
    assert f"tricopter.c: {FLAGS[flag]}" in proc.stderr and "-fno-finite-math-only" in proc.stderr, proc.stderr


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("compiler", ["gcc", "clang"])
def test_the_way_out_keeps_fast_math_and_still_refuses_nan_and_inf(generated_dir, tmp_path, compiler, precision):
    """-Ofast (which is -O3 -ffast-math) with -fno-finite-math-only after it."""
    (tmp_path / "driver.c").write_text(DRIVER)
    exe = tmp_path / "driver"
    subprocess.run([find_tool(compiler), "-Ofast", "-fno-finite-math-only", *PRECISIONS[precision],
                    f"-I{generated_dir}", str(tmp_path / "driver.c"), str(generated_dir / "tricopter.c"), "-lm",
                    "-o", str(exe)], check=True, capture_output=True)
    rows = [line.split() for line in subprocess.run([str(exe)], check=True, capture_output=True,
                                                    text=True).stdout.splitlines()]
    ok, measurement, reference = (_status(generated_dir, n) for n in ("OK", "ERR_MEASUREMENT", "ERR_REFERENCE"))
    expected = [ok, measurement, ok, measurement, ok, measurement, ok, reference, ok, reference]
    assert [int(r[0]) for r in rows] == expected, rows
    for i in range(1, len(rows), 2):  # each refused step holds the good step's command before it
        assert rows[i][1:] == rows[i - 1][1:], (i, rows)
        assert float(rows[i][1]) > 0 and all(abs(float(x)) < 1e3 for x in rows[i][1:])


@pytest.mark.parametrize("precision", PRECISIONS)
@pytest.mark.parametrize("defeat", ["-U__FINITE_MATH_ONLY__", "-D__FINITE_MATH_ONLY__=0"])
def test_a_finite_math_build_that_hides_its_macro_does_not_arm(generated_dir, tmp_path, defeat, precision):
    """gcc -ffast-math with its macro undefined compiles past the #error and folds every NaN test to
    "finite" (an outsider's find: NaN inputs returned TRI_OK with f = NaN); init's own NaN probe then refuses
    to arm (TRI_ERR_NUMERIC), so every step returns it with f = 0 and delta = 0."""
    (tmp_path / "driver.c").write_text(DRIVER)
    exe = tmp_path / "driver"
    subprocess.run([find_tool("gcc"), "-O2", "-ffast-math", defeat, *PRECISIONS[precision], f"-I{generated_dir}",
                    str(tmp_path / "driver.c"), str(generated_dir / "tricopter.c"), "-lm", "-o", str(exe)],
                   check=True, capture_output=True)
    rows = [line.split() for line in subprocess.run([str(exe)], check=True, capture_output=True,
                                                    text=True).stdout.splitlines()]
    assert rows and all(int(r[0]) == _status(generated_dir, "ERR_NUMERIC") and r[1:] == ["0"] * 4 for r in rows), rows
