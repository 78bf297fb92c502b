"""libFuzzer runs of the generated C: ``tririse fuzz``, and verify/test_fuzzing.py in CI.

Each harness in verify/fuzz/ is built with clang ``-fsanitize=fuzzer,address,undefined`` against
the generated sources and run for a bounded time on a scratch copy of its committed corpus
(verify/fuzz/corpus/<target>/), so a run never changes the repository; ``merge`` folds the new
inputs that add coverage back into the committed corpus.  A finding is a crash, a sanitizer report
or a harness assertion (__builtin_trap); libFuzzer then exits non-zero and writes the input.
"""
from __future__ import annotations

import re
import shutil
import struct
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from tririse.core.layout import GAIN_FIELDS, PARAM_FIELDS, REFERENCE_FIELDS, STATE_FIELDS, layout_size, layout_slices

from tririse.verify.bindings.clib import find_compiler

HERE = Path(__file__).parents[1] / "fuzz"  # verify/fuzz: the harnesses and their corpus
TARGETS = ("controller_step", "wrench_inverse")
FLAGS = ("-O1", "-g", "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all", "-Wall", "-Wextra",
         "-Werror")


@dataclass(frozen=True)
class FuzzRun:
    target: str
    seconds: float
    executions: int
    corpus_before: int
    corpus_after: int
    returncode: int
    log: str

    @property
    def ok(self) -> bool:
        return self.returncode == 0


def corpus_dir(target: str) -> Path:
    return HERE / "corpus" / target


def build(target: str, generated_dir: Path, out_dir: Path) -> Path:
    if target not in TARGETS:
        raise ValueError(f"unknown fuzz target {target!r} (expected one of {', '.join(TARGETS)})")
    clang = find_compiler("clang")
    exe = Path(out_dir) / f"fuzz_{target}"
    cmd = [clang, *FLAGS, f"-I{generated_dir}", str(HERE / f"fuzz_{target}.c"),
           str(Path(generated_dir) / "tricopter.c"), "-lm", "-o", str(exe)]
    proc = subprocess.run(cmd, capture_output=True, text=True)
    if proc.returncode:
        raise RuntimeError(f"building fuzz_{target} failed:\n{' '.join(cmd)}\n{proc.stderr}")
    return exe


def run(target: str, generated_dir: Path, seconds: float, merge: bool = False, seed: int = 1,
        runs: int | None = None) -> FuzzRun:
    """Fuzz ``target`` for ``seconds`` (and at most ``runs`` executions) on a scratch copy of its corpus;
    with ``merge``, add the inputs that cover new code to the committed corpus.  With ``runs`` and a
    fixed seed, every machine fast enough to reach the budget explores as much, along nearly the same path."""
    with tempfile.TemporaryDirectory(prefix=f"tririse-fuzz-{target}-") as tmp:
        tmp = Path(tmp)
        exe = build(target, generated_dir, tmp)
        scratch = tmp / "corpus"
        shutil.copytree(corpus_dir(target), scratch)
        before = len(list(scratch.iterdir()))
        budget = [f"-runs={runs}"] if runs is not None else []
        proc = subprocess.run([str(exe), str(scratch), f"-max_total_time={int(seconds)}", f"-seed={seed}", *budget,
                               "-print_final_stats=1", "-max_len=4096", f"-artifact_prefix={tmp}/"],
                              capture_output=True, text=True, cwd=tmp)
        log = proc.stdout + proc.stderr
        executions = re.search(r"stat::number_of_executed_units:\s*(\d+)", log)
        if merge and proc.returncode == 0:
            subprocess.run([str(exe), "-merge=1", str(corpus_dir(target)), str(scratch)], capture_output=True,
                           text=True, check=True, cwd=tmp)
        after = len(list(scratch.iterdir()))
        return FuzzRun(target, seconds, int(executions.group(1)) if executions else 0, before, after,
                       proc.returncode, log)


# --- The hand-made seeds of the committed corpus ------------------------------------------
N_V = sum(layout_size(f) for f in (PARAM_FIELDS, GAIN_FIELDS, STATE_FIELDS, REFERENCE_FIELDS)) + 1
MEASUREMENT = layout_size(PARAM_FIELDS) + layout_size(GAIN_FIELDS)
REFERENCE = MEASUREMENT + layout_size(STATE_FIELDS)
STEP = bytes([N_V]) + bytes(8)
SERVO_LAG = layout_size(PARAM_FIELDS) + layout_slices(GAIN_FIELDS)["servo_lag"].start


def raw(index: int, value: float) -> bytes:
    return bytes([128 + index]) + struct.pack("<d", value)


def nudge(index: int, amount: float) -> bytes:
    return bytes([index]) + struct.pack("<i", int(amount * 2**24)) + bytes(4)


def controller_seeds() -> dict[str, bytes]:
    """Records of verify/fuzz/fuzz_controller_step.c: (op, 8 bytes)."""
    return {
        "hover_steps": STEP * 20,
        "nan_roll": STEP * 3 + raw(MEASUREMENT + 6, float("nan")) + STEP * 2,
        "inf_reference": STEP + raw(REFERENCE + 2, float("inf")) + STEP,
        "big_position_error": STEP + nudge(MEASUREMENT + 0, 50.0) + STEP * 5,
        "yaw_flips": b"".join(nudge(REFERENCE + 12, 3.0) + STEP * 3 + nudge(REFERENCE + 12, -3.0) + STEP * 3
                              for _ in range(3)),
        "pitch_90": raw(MEASUREMENT + 7, 1.5707963267948966) + STEP,
        "dive": raw(REFERENCE + 8, -20.0) + STEP * 2,
        "bad_gain": raw(layout_size(PARAM_FIELDS) + 20, -1.0) + STEP,
        "tiny_f_max": raw(10, 0.5) + STEP * 4,
        "long_dt": raw(N_V - 1, 5.0) + STEP,
        "servo_lag_turns": raw(SERVO_LAG, 0.05) + b"".join(nudge(REFERENCE + 12, 2.0) + STEP * 4 for _ in range(4)),
    }


def wrench_seeds() -> dict[str, bytes]:
    pack = lambda *w: struct.pack("<4d", *w)  # noqa: E731
    return {"hover": pack(4.905, 0, 0, 0), "torques": pack(5.0, 0.1, -0.2, 0.05) + bytes([128, 128, 128, 128]),
            "zero": pack(0, 0, 0, 0), "huge": pack(1e200, -1e200, 1e199, 3.0), "nan": pack(float("nan"), 0, 0, 0)}


def write_seeds() -> None:
    """Write the hand-made seeds of the committed corpus (``tririse fuzz --write-seeds``); the
    fuzzer's own additions come from ``tririse fuzz --merge``."""
    for target, seeds in (("controller_step", controller_seeds()), ("wrench_inverse", wrench_seeds())):
        folder = corpus_dir(target)
        folder.mkdir(parents=True, exist_ok=True)
        for name, data in seeds.items():
            (folder / f"seed_{name}").write_bytes(data)
