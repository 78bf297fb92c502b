"""libFuzzer runs of the generated C: ``tririse fuzz``, and verify/checks/test_fuzzing.py in CI.

Each harness in verify/fuzz/ is built with clang ``-fsanitize=fuzzer,address,undefined`` against
the generated sources, in each precision it covers (the controller's in double and in float), and run
for a bounded time on a scratch copy of its committed corpus (verify/fuzz/corpus/<target>/), so a run
never changes the repository; ``merge`` folds the new inputs that add coverage back into the committed
corpus.  A finding is a crash, a sanitizer report or a harness assertion (__builtin_trap); libFuzzer then
exits non-zero and writes the input, which the run keeps (FuzzRun.crashes).
"""
from __future__ import annotations

import re
import shutil
import struct
import tempfile
from dataclasses import dataclass
from pathlib import Path

from tririse.airframes.tricopter.tables import (
    GAIN_DEFAULTS,
    GAIN_FIELDS,
    LAW_NAMES,
    PAPER_OFF,
    PARAM_FIELDS,
    REFERENCE_FIELDS,
)
from tririse.core.layout import STATE_FIELDS, layout_size, layout_slices
from tririse.toolchain.tools import run_tool

# verify/fuzz, resolved: --merge adds to the checkout's corpus, not to the links of a strict editable install
HERE = Path(__file__).resolve().parents[1] / "fuzz"
TARGETS = ("controller_step", "wrench_inverse")
#: The precisions each harness is built in, with their flags (fuzz_wrench_inverse.c is written in double).
PRECISIONS = {"controller_step": {"double": (), "float": ("-DTRI_SINGLE_PRECISION",)},
              "wrench_inverse": {"double": ()}}
FLAGS = ("-O1", "-g", "-fsanitize=fuzzer,address,undefined", "-fno-sanitize-recover=all", "-Wall", "-Wextra",
         "-Werror")
#: The extensions the controller harness switches, one bit each: the fields of PAPER_OFF, in order.
EXTENSIONS = tuple(dict.fromkeys(name for name, _ in PAPER_OFF))
#: The on-value of a switched entry whose default is off (0): servo_lag, a hobby servo's 20 ms; a 2 Hz filter on
#: position and velocity before the observer.
SWITCH_ON = {("servo_lag", 0): 0.02, ("filter_hz", 0): 2.0, ("filter_hz", 1): 2.0}


@dataclass(frozen=True)
class FuzzRun:
    """One fuzzing run of a target, over each of its precisions in turn (on one scratch corpus)."""

    target: str
    seconds: float
    executions: int
    corpus_before: int
    corpus_after: int
    returncode: int
    log: str
    #: executions per precision, in the order run (a finding stops the run: the later ones are absent)
    by_precision: dict[str, int]
    #: the inputs libFuzzer wrote for a finding (crash-*, timeout-*, ...), by file name
    crashes: dict[str, bytes]

    @property
    def ok(self) -> bool:
        return self.returncode == 0


def corpus_dir(target: str) -> Path:
    return HERE / "corpus" / target


def switches_header() -> str:
    """fuzz_switches.h of the controller harness: its laws (header byte 0) and, for each entry of
    PAPER_OFF, its extension's bit (header byte 1) and the value that switches it on."""
    rows = []
    for name, entry in PAPER_OFF:
        on = GAIN_DEFAULTS[name][entry] or SWITCH_ON[name, entry]
        rows.append(f"  {{{EXTENSIONS.index(name)}, offsetof(tri_gains, {name}) / sizeof(tri_real) + {entry}, "
                    f"{on!r}}}, /* {name}[{entry}] */")
    laws = ", ".join(f"TRI_LAW_{name.upper()}" for name in LAW_NAMES)
    return "\n".join([
        "/* fuzz_switches.h: written by verify/checks/fuzzing.py from airframes.tricopter.tables (LAW_NAMES,",
        " * PAPER_OFF, GAIN_DEFAULTS) for verify/fuzz/fuzz_controller_step.c. */",
        f"#define FUZZ_N_LAWS {len(LAW_NAMES)}",
        f"static const int fuzz_laws[FUZZ_N_LAWS] = {{{laws}}};",
        f"#define FUZZ_N_SWITCH {len(PAPER_OFF)}",
        "static const struct { unsigned extension; size_t entry; double on; } fuzz_switch[FUZZ_N_SWITCH] = {",
        *rows, "};", ""])


def build(target: str, generated_dir: Path, out_dir: Path, precision: str = "double") -> Path:
    """Compile the harness of ``target`` in ``precision`` into ``out_dir``; the executable's path."""
    if target not in TARGETS:
        raise ValueError(f"unknown fuzz target {target!r} (expected one of {', '.join(TARGETS)})")
    if precision not in PRECISIONS[target]:
        raise ValueError(f"fuzz_{target} has no {precision!r} build (expected one of {', '.join(PRECISIONS[target])})")
    out_dir = Path(out_dir)
    (out_dir / "fuzz_switches.h").write_text(switches_header())
    exe = out_dir / f"fuzz_{target}_{precision}"
    run_tool(["clang", *FLAGS, *PRECISIONS[target][precision], f"-I{generated_dir}", f"-I{out_dir}",
              HERE / f"fuzz_{target}.c", Path(generated_dir) / "tricopter.c", "-lm", "-o", exe],
             what=f"building fuzz_{target} ({precision})")
    return exe


#: The memory a fuzzing process may grow by before libFuzzer calls it out of memory [MB] (its default limit).
RSS_GROWTH_MB = 2048


def _rss_limit_mb() -> int:
    """libFuzzer's -rss_limit_mb for a child of this process.  Linux carries a process's peak RSS across
    fork and exec (getrusage's ru_maxrss, which libFuzzer reads), so a fuzzer started from a test run that has
    grown to 2.2 GB began "out of memory" at its first input; the limit is this process's peak plus the growth."""
    import resource

    return RSS_GROWTH_MB + resource.getrusage(resource.RUSAGE_SELF).ru_maxrss // 1024


def run(target: str, generated_dir: Path, seconds: float, merge: bool = False, seed: int = 1,
        runs: int | None = None, precisions: tuple[str, ...] | None = None) -> FuzzRun:
    """Fuzz ``target`` for ``seconds`` (and at most ``runs`` executions), shared equally by its
    precisions, one after the other on one scratch copy of its committed corpus, so that the float build
    starts from what the double one found.  With ``merge``, add the inputs that cover new code in either
    build to the committed corpus.  With ``runs`` and a fixed seed, every machine fast enough to reach the
    budget explores as much, along nearly the same path.
    ``precisions``: a subset of PRECISIONS[target] to run (default all)."""
    precisions = tuple(PRECISIONS[target]) if precisions is None else precisions
    share_seconds = max(1, int(seconds / len(precisions)))
    budget = [f"-runs={max(1, runs // len(precisions))}"] if runs is not None else []
    with tempfile.TemporaryDirectory(prefix=f"tririse-fuzz-{target}-") as tmp:
        tmp = Path(tmp)
        scratch = tmp / "corpus"
        shutil.copytree(corpus_dir(target), scratch)
        before = len(list(scratch.iterdir()))
        logs, by_precision, returncode = [], {}, 0
        for precision in precisions:
            exe = build(target, generated_dir, tmp, precision)
            artifacts = tmp / f"artifacts-{precision}"
            artifacts.mkdir()
            # a finding is libFuzzer's non-zero exit, which the run reports (FuzzRun.ok), not an error
            proc = run_tool([exe, scratch, f"-max_total_time={share_seconds}", f"-seed={seed}", *budget,
                             "-print_final_stats=1", "-max_len=4096", f"-rss_limit_mb={_rss_limit_mb()}",
                             f"-artifact_prefix={artifacts}/"], check=False, cwd=tmp)
            log = proc.stdout + proc.stderr
            logs.append(f"=== fuzz_{target} ({precision}) ===\n{log}")
            executions = re.search(r"stat::number_of_executed_units:\s*(\d+)", log)
            by_precision[precision] = int(executions.group(1)) if executions else 0
            if proc.returncode:
                returncode = proc.returncode
                break
        if merge and returncode == 0:
            for precision in precisions:
                run_tool([tmp / f"fuzz_{target}_{precision}", "-merge=1", corpus_dir(target), scratch], cwd=tmp)
        crashes = {f.name: f.read_bytes() for f in tmp.glob("artifacts-*/*")}
        return FuzzRun(target, seconds, sum(by_precision.values()), before, len(list(scratch.iterdir())),
                       returncode, "\n".join(logs), by_precision, crashes)


# --- The hand-made seeds of the committed corpus, by field name ------------------------------
def _offsets() -> dict[str, dict[str, slice]]:
    """The slices of each struct's fields in the harness's flat vector v (params, gains, measurement,
    reference, then dt)."""
    out, start = {}, 0
    for struct_name, fields in (("params", PARAM_FIELDS), ("gains", GAIN_FIELDS), ("measurement", STATE_FIELDS),
                                ("reference", REFERENCE_FIELDS)):
        out[struct_name] = {name: slice(start + s.start, start + s.stop) for name, s in layout_slices(fields).items()}
        start += layout_size(fields)
    out["dt"] = {"dt": slice(start, start + 1)}
    return out


V = _offsets()
N_V = V["dt"]["dt"].stop  # the step record's index


def at(struct_name: str, field: str, entry: int = 0) -> int:
    """Index in v of entry ``entry`` of ``struct_name``'s ``field`` (struct_name: params, gains,
    measurement, reference, dt)."""
    s = V[struct_name][field]
    if not 0 <= entry < s.stop - s.start:
        raise IndexError(f"{struct_name}.{field} has no entry {entry}")
    return s.start + entry


def header(law: str = "rise", extensions: tuple[str, ...] | None = None) -> bytes:
    """The 2-byte header: ``law`` (a LAW_NAMES key) and the EXTENSIONS switched on (default: those
    tri_gains_default switches on)."""
    if extensions is None:
        extensions = tuple(dict.fromkeys(name for name, entry in PAPER_OFF if GAIN_DEFAULTS[name][entry]))
    unknown = set(extensions) - set(EXTENSIONS)
    if unknown:
        raise ValueError(f"unknown extensions {sorted(unknown)} (expected some of {', '.join(EXTENSIONS)})")
    return bytes([list(LAW_NAMES).index(law), sum(1 << EXTENSIONS.index(name) for name in extensions)])


def raw(index: int, value: float) -> bytes:
    """The record that sets v[index] = value."""
    return bytes([128 + index]) + struct.pack("<d", value)


def nudge(index: int, amount: float = 0.0, doublings: float = 0.0) -> bytes:
    """The record that sets v[index] = v[index] 2^doublings + amount (doublings in steps of 1/16, in [-8, 8),
    amount in [-128, 128))."""
    if not (-8.0 <= doublings < 8.0 and -128.0 <= amount < 128.0):
        raise ValueError(f"a nudge doubles -8 to 8 times and adds -128 to 128, not {doublings}, {amount}")
    return bytes([index]) + struct.pack("<ib", int(amount * 2**24), round(doublings * 16)) + bytes(3)


def step(n: int = 1) -> bytes:
    """The record that runs ``n`` steps, 1 to 16."""
    if not 1 <= n <= 16:
        raise ValueError(f"a step record runs 1 to 16 steps, not {n}")
    return bytes([N_V, n - 1]) + bytes(7)


NONFINITE = {"nan": float("nan"), "inf": float("inf"), "minus_inf": float("-inf")}
#: The configurations every flight of controller_seeds() is seeded in: (law, extensions on).
CONFIGS = {"default": ("rise", None), "all_on": ("rise", EXTENSIONS), "all_off": ("rise", ()),
           "pd_all_on": ("pd", EXTENSIONS), "paper": ("paper", EXTENSIONS)}


def controller_seeds() -> dict[str, bytes]:
    """Seeds of verify/fuzz/fuzz_controller_step.c: each flight below in each of CONFIGS, and every input
    entry non-finite."""
    psi = at("reference", "psi_d")
    climb = step() + nudge(at("reference", "xi_d", 2), 40.0) + step(4)  # the envelope clamps the demand from here
    flights = {
        "hover_steps": step(16) + step(4),
        "nan_roll": step(3) + raw(at("measurement", "eta", 0), float("nan")) + step(2),
        "inf_reference": step() + raw(at("reference", "xi_d", 2), float("inf")) + step(),
        "big_position_error": step() + nudge(at("measurement", "xi", 0), 50.0) + step(5),
        "climb_40m": climb + step(4),
        "yaw_flips": b"".join(nudge(psi, 3.0) + step(3) + nudge(psi, -3.0) + step(3) for _ in range(3)),
        "pitch_90": raw(at("measurement", "eta", 1), 1.5707963267948966) + step(),
        "dive": raw(at("reference", "xi_d_ddot", 2), -20.0) + step(2),
        "bad_gain": raw(at("gains", "alpha_eta", 1), -1.0) + step(),
        "nan_gain": raw(at("gains", "observer"), float("nan")) + step(),
        "gain_beyond_range": nudge(at("gains", "filter_hz", 2), doublings=5.0) * 2 + step(),  # 30 Hz -> 30 kHz
        "gains_scaled": nudge(at("gains", "observer"), doublings=3.0)
        + nudge(at("gains", "motor_lead", 1), doublings=-2.0) + step(8),
        "tiny_f_max": raw(at("params", "f_max"), 0.5) + step(4),
        "nan_param": raw(at("params", "m"), float("nan")) + step(),
        "long_dt": raw(at("dt", "dt"), 5.0) + step(),
        "subnormal_dt": raw(at("dt", "dt"), 1e-320) + step(3),
        # the envelope's tilt bound in float at tilt_max near pi/2, where cos(tilt) is off by 1.9e-5 relative (CI's
        # fuzzer found it against a relative bound; the angle is within 0.2 ulp)
        "tilt_near_vertical": raw(at("gains", "tilt_max"), 1.5691873091789337)
        + raw(at("gains", "thrust_range", 0), 0.0013522401873721952)
        + raw(at("measurement", "xi", 0), -426.8065811676515)
        + raw(at("measurement", "xi", 1), 366.1683573665721) + step(3),
        "servo_lag_turns": raw(at("gains", "servo_lag"), 0.05) + b"".join(nudge(psi, 2.0) + step(4) for _ in range(4)),
    }
    seeds = {f"{flight}_{config}": header(*CONFIGS[config]) + records
             for flight, records in flights.items() for config in CONFIGS}
    # every entry of every input NaN and +-Inf, with every extension on: the configuration's before the first
    # step, the flight's while the envelope clamps a 40 m climb (where a clamp or select can hide one)
    for struct_name, fields in V.items():
        for field, entries in fields.items():
            for entry in range(entries.stop - entries.start):
                for kind, value in NONFINITE.items():
                    record = raw(at(struct_name, field, entry), value)
                    records = record + step() if struct_name in ("params", "gains") else climb + record + step(2)
                    seeds[f"{kind}_{struct_name}_{field}_{entry}"] = header("rise", EXTENSIONS) + records
    return seeds


def wrench_seeds() -> dict[str, bytes]:
    pack = lambda *w: struct.pack("<4d", *w)  # noqa: E731
    return {"hover": pack(4.905, 0, 0, 0), "torques": pack(5.0, 0.1, -0.2, 0.05) + bytes([128, 128, 128, 128]),
            "zero": pack(0, 0, 0, 0), "huge": pack(1e200, -1e200, 1e199, 3.0), "nan": pack(float("nan"), 0, 0, 0)}


def write_seeds() -> None:
    """Write the hand-made seeds of the committed corpus (``tririse fuzz --write-seeds``), replacing the
    earlier ones (seed_*); the fuzzer's own additions come from ``tririse fuzz --merge``."""
    for target, seeds in (("controller_step", controller_seeds()), ("wrench_inverse", wrench_seeds())):
        folder = corpus_dir(target)
        folder.mkdir(parents=True, exist_ok=True)
        for old in folder.glob("seed_*"):
            if old.name.removeprefix("seed_") not in seeds:
                old.unlink()
        for name, data in seeds.items():
            (folder / f"seed_{name}").write_bytes(data)
