"""The libFuzzer harnesses of verify/fuzz/ run a fixed budget of executions (seed 1) with zero findings, in
each precision, and the controller's harness does find a planted bug of each kind it asserts against, in
double and in float, within that budget (so a green run means something)."""
import os
import re
import shutil
import time

import pytest

from tririse.verify.checks import fuzzing

#: Executions per target, with seed 1, shared equally by its precisions (the controller's: double, then
#: float): the same amount of exploration on every machine (a time bound alone explores further on a
#: faster one; that is how a finding once surfaced in CI).  The sequence is close to, not exactly, the same.
#: An execution of the controller's harness flies any law and extension setting, with up to 16 steps a record:
#: 600,000 of them (300,000 a precision) take about what 1,000,000 of the earlier one-configuration harness did
#: (40-65 s against 45-60 s on a shared 2-core machine).
RUNS = {"controller_step": 600_000, "wrench_inverse": 10_000_000}
#: A cap in seconds per target (shared by its precisions) for slow machines (then a prefix of the same
#: sequence); CI sets it (.ci/run).
SECONDS = float(os.environ.get("TRIRISE_FUZZ_SECONDS", "60"))


@pytest.mark.parametrize("target", fuzzing.TARGETS)
def test_fuzzing_finds_nothing(generated_dir, target):
    t0 = time.perf_counter()
    run = fuzzing.run(target, generated_dir, SECONDS, runs=RUNS[target])
    print(f"{target}: {run.executions} executions {run.by_precision} in {time.perf_counter() - t0:.0f} s "
          f"(budget {RUNS[target]:,}, cap {SECONDS:g} s), corpus {run.corpus_before} -> {run.corpus_after}")
    assert run.ok, run.log[-4000:]
    assert set(run.by_precision) == set(fuzzing.PRECISIONS[target])
    assert min(run.by_precision.values()) > 1000 and run.corpus_before >= 5


def _clamp_removed(src: str) -> str:
    """The saturation's final clamp to f_max removed, and f3 pushed 1 mN beyond the exact inverse."""
    clamp = "      if (f[i] >= at_max) f[i] = s->f_max, flags |= TRI_SAT_MOTOR;\n"
    tail = "  f[2] = TRI_SQRT(a * a + b * b);\n"
    assert clamp in src and tail in src
    return src.replace(clamp, "      (void)at_max;\n").replace(tail,
                                                            "  f[2] = TRI_SQRT(a * a + b * b) + TRI_C(1e-3);\n")


def _reference_probe_removed(src: str) -> str:
    """xi_d_dddot[2] left out of the step's finiteness probe: with the envelope clamping the vertical demand,
    a NaN there returns TRI_OK (the bug an outsider's fuzzer found)."""
    probe = re.compile(r"(    (a\d+) = r->xi_d_dddot\[2\];\n)    probe \+= \2;\n")
    assert len(probe.findall(src)) == 1
    return probe.sub(r"\1", src)


def _gain_check_removed(src: str) -> str:
    """tri_controller_init's finiteness test of h dropped: h = +Inf passes h >= 0, and init returns TRI_OK."""
    check = "if (!(g->h_eta[i] >= TRI_C(0.0) && isfinite(g->h_eta[i])))"
    assert src.count(check) == 1
    return src.replace(check, "if (!(g->h_eta[i] >= TRI_C(0.0)))")


#: Each planted bug, and the harness assertion (a line of fuzz_controller_step.c) that must catch it.
BUGS = {"command_beyond_f_max": (_clamp_removed, "cmd.f[i] <= c.params.f_max"),
        "nonfinite_reference_ok": (_reference_probe_removed, "check(finite_input || status != TRI_OK);"),
        "nonfinite_gain_ok": (_gain_check_removed, "check(config_finite || status != TRI_OK);")}


@pytest.mark.parametrize("precision", fuzzing.PRECISIONS["controller_step"])
@pytest.mark.parametrize("bug", BUGS)
def test_the_controller_harness_catches_a_planted_bug(generated_dir, tmp_path, bug, precision):
    """Plant the bug in a copy of the generated C; the fuzzer must find it within the CI budget of one
    precision, by the assertion meant for it."""
    plant, assertion = BUGS[bug]
    broken = tmp_path / "generated"
    shutil.copytree(generated_dir, broken)
    (broken / "tricopter.c").write_text(plant((broken / "tricopter.c").read_text()))
    shares = len(fuzzing.PRECISIONS["controller_step"])
    run = fuzzing.run("controller_step", broken, SECONDS / shares, runs=RUNS["controller_step"] // shares,
                      precisions=(precision,))
    print(f"{bug} ({precision}): found after {run.executions} executions")
    assert not run.ok and "deadly signal" in run.log and run.crashes, run.log[-4000:]
    line = re.search(r"in LLVMFuzzerTestOneInput \S*fuzz_controller_step\.c:(\d+)", run.log)
    assert line, run.log[-4000:]
    source = (fuzzing.HERE / "fuzz_controller_step.c").read_text().splitlines()
    assert assertion in source[int(line.group(1)) - 1], source[int(line.group(1)) - 1]


def test_a_fuzzer_started_from_a_large_process_is_not_out_of_memory_at_once(generated_dir):
    """Linux hands a process's peak RSS on through fork and exec; a fuzzer started from a test run past
    libFuzzer's 2 GB default limit failed at its first input ("out-of-memory"), as in the full suite."""
    import subprocess
    import sys

    script = ("import numpy as np, pathlib\n"
              "a = np.ones(int(2.5e9 // 8)); a[:] = 2.0; del a\n"
              "from tririse.verify.checks import fuzzing\n"
              # libFuzzer checks its RSS each second
              f"r = fuzzing.run('wrench_inverse', pathlib.Path({str(generated_dir)!r}), 4)\n"
              "assert r.ok, r.log[-2000:]\n")
    proc = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]


def test_the_committed_seeds_are_those_the_layout_produces():
    """The hand-made seeds address v by field name (fuzzing.at, from airframes.tricopter.tables); a field added to a
    struct shifts the positions they encode, and this names the seeds to rewrite with `tririse fuzz --write-seeds`."""
    for target, seeds in (("controller_step", fuzzing.controller_seeds()), ("wrench_inverse", fuzzing.wrench_seeds())):
        committed = {p.name.removeprefix("seed_"): p.read_bytes() for p in fuzzing.corpus_dir(target).glob("seed_*")}
        stale = sorted(name for name in set(seeds) | set(committed) if seeds.get(name) != committed.get(name))
        assert not stale, f"{target}: {len(stale)} seeds differ from the layout's, e.g. {stale[:5]}; " \
                          "run `tririse fuzz --write-seeds`"
