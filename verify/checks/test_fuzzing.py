"""The libFuzzer harnesses of verify/fuzz/ run a fixed budget of executions (seed 1) with zero findings, and
a harness does find a planted bug (so a green run means something)."""
import os
import shutil

import pytest

from tririse.verify.checks import fuzzing

#: Executions per target, with seed 1: the same amount of exploration on every machine (a time bound alone
#: explores further on a faster one; that is how a finding once surfaced in CI).  The sequence is close to,
#: not exactly, the same (two runs grew the controller corpus to 1,058 and 1,073 inputs).
#: `tririse fuzz --seconds 120` explored 3.9 M and 91 M executions of the two with zero findings.
RUNS = {"controller_step": 1_000_000, "wrench_inverse": 10_000_000}
#: A cap in seconds per target for slow machines (then a prefix of the same sequence); CI sets it (.ci/run).
SECONDS = float(os.environ.get("TRIRISE_FUZZ_SECONDS", "60"))


@pytest.mark.parametrize("target", fuzzing.TARGETS)
def test_fuzzing_finds_nothing(generated_dir, target):
    run = fuzzing.run(target, generated_dir, SECONDS, runs=RUNS[target])
    print(f"{target}: {run.executions} executions (budget {RUNS[target]:,}, cap {SECONDS:g} s), "
          f"corpus {run.corpus_before} -> {run.corpus_after}")
    assert run.ok, run.log[-4000:]
    assert run.executions > 1000 and run.corpus_before >= 5


def test_the_controller_harness_catches_a_command_beyond_the_limits(generated_dir, tmp_path):
    """Plant a bug: the saturation's final clamp to f_max removed.  The fuzzer must find it."""
    broken = tmp_path / "generated"
    shutil.copytree(generated_dir, broken)
    src = (broken / "tricopter.c").read_text()
    clamp = "      if (f[i] >= at_max) f[i] = s->f_max, flags |= TRI_SAT_MOTOR;\n"
    tail = "  f[2] = TRI_SQRT(a * a + b * b);\n"
    assert clamp in src and tail in src
    (broken / "tricopter.c").write_text(src.replace(clamp, "      (void)at_max;\n").replace(
        tail, "  f[2] = TRI_SQRT(a * a + b * b) + TRI_C(1e-3);\n"))
    run = fuzzing.run("controller_step", broken, 30)
    assert not run.ok and "deadly signal" in run.log
