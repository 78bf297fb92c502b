"""The ``tririse`` command: generate, check, verify, simulate, compare, and ``all`` (the main job)."""
from __future__ import annotations

import argparse
import shutil
import signal
import sys
import threading
import time
from pathlib import Path

import tririse
from tririse.airframes.tricopter.tables import LAW_NAMES
from tririse.codegen.writer_manifest import OutputError
from tririse.core import paths
from tririse.core.inputs import InputError

from . import bench_commands, check_commands, codegen_commands, flight_commands
from .output import report, say


def _all(args) -> int:
    """generate, check, verify, simulate (and embedded): each step is its own command line, parsed as
    the user would type it."""
    t0 = time.perf_counter()
    common = ["--params", str(args.params)]
    folder = ["--generated", str(args.generated)]
    steps = [("generate", ["generate", *common, "--out", str(args.generated)]),
             ("check", ["check", *common, *folder]),
             ("verify", ["verify", *common, *folder, "-n", str(args.n), "--seed", str(args.seed)]),
             ("simulate the paper's experiment", ["simulate", str(paths.PAPER_SCENARIO), "--out", str(args.results),
                                                  "--strict", *folder])]
    missing = [t for t in ("arm-none-eabi-gcc", "qemu-system-arm", "cppcheck") if shutil.which(t) is None]
    if missing:
        say(f"note: the embedded checks need {', '.join(missing)}, which are not installed; "
            "`make test` installs them (Debian, as root). They are left out of this run.")
    else:
        steps.append(("embedded target (Cortex-M4F)", ["embedded", *common, *folder]))
    for step, argv in steps:
        say(f"\n== {step} ==")
        step_args = parser().parse_args(argv)
        if step_args.func(step_args):
            say(f"\nstopped: '{step}' failed")
            return 1
    say(f"\nsummary: {' -> '.join(['derive', *(name.split()[0] for name, _ in steps)])} passed in "
        f"{time.perf_counter() - t0:.1f} s; figures and metrics in {args.results}")
    return 0


def _count(minimum: int, maximum: int | None = None, why: str = ""):
    """argparse type: a whole number >= ``minimum`` (and <= ``maximum``, for ``why``)."""
    def parse(text: str) -> int:
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"{text[:40]!r} is not a whole number") from None
        if value < minimum:
            raise argparse.ArgumentTypeError(f"{value} is below {minimum}")
        if maximum is not None and value > maximum:
            raise argparse.ArgumentTypeError(f"{value:.3g} is above {maximum:,}, {why}" if value > 10**15 else
                                             f"{value:,} is above {maximum:,}, {why}")
        return value
    return parse


#: verify -n: the allocation check holds every one of its demands (about 0.5 KB each) and the
#: equivalence check an error per sample, so that the bound keeps verify within about 0.5 GB.
VERIFY_MAX_N = 1_000_000
#: montecarlo -n: a campaign keeps every run's record (about 1.5 KB, with its line of montecarlo.json).
MONTECARLO_MAX_N = 100_000


def _path(text: str) -> Path:
    """argparse type: a path, not empty (Path("") would silently be the current folder)."""
    if not text:
        raise argparse.ArgumentTypeError("an empty path; name a file or folder ('.' for the current folder)")
    return Path(text)


def _seconds(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number") from None
    if not 0 < value < 1e6:
        raise argparse.ArgumentTypeError(f"{text} is not a positive number of seconds below 1e6")
    return value


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(prog="tririse", description=__doc__)
    ap.add_argument("--version", action="version", version=f"tririse {tririse.__version__}")
    sub = ap.add_subparsers(dest="command", required=True)

    def add(name, fn, help_, params=True, generated=True, out=None):
        p = sub.add_parser(name, help=help_)
        if params:  # a scenario names its own parameter files
            p.add_argument("--params", type=_path, default=paths.DEFAULT_PARAMS,
                           help="vehicle parameter file (TOML; default: the paper's vehicle)")
        if generated:
            p.add_argument("--generated", type=_path, default=paths.GENERATED,
                           help="folder of the generated C (default: ./generated)")
        if out is not None:
            p.add_argument("--out", type=_path, required=out is True, default=None if out is True else out,
                           help="output folder; tririse replaces only the files it wrote there"
                           + ("" if out is True else f" (default: ./{out})"))
            p.add_argument("--keep-other-files", action="store_true",
                           help="write beside files in --out that tririse did not write (never over them)")
            p.add_argument("--overwrite-edited", action="store_true",
                           help="replace generated files in --out that were edited since tririse wrote them")
        p.set_defaults(func=fn)
        return p

    _add_c_commands(add)
    _add_flight_commands(add)
    return ap


def _add_c_commands(add) -> None:
    """The commands on the generated C: generate, check, verify, all, embedded, bench, fuzz."""
    p = add("generate", codegen_commands.generate, "derive the model and write the generated C", generated=False,
            out=paths.GENERATED)
    p.add_argument("--no-cache", action="store_true", help="derive again even if nothing changed")
    p = add("check", codegen_commands.check, "fail if a folder of generated C differs from a fresh generation")
    p.add_argument("--no-cache", action="store_true", help="derive again instead of using the cache")
    p.add_argument("--json", type=_path, metavar="FILE", help="also write the result as JSON ('-': stdout)")
    for name, fn, help_ in (("verify", check_commands.verify,
                             "compile the generated C and compare it with the numpy reference"),
                            ("all", _all, "the main job: generate, check, verify, simulate, embedded, with a summary")):
        p = add(name, fn, help_)
        p.add_argument("-n", type=_count(1, VERIFY_MAX_N, "the most the checks hold in memory (about 0.5 GB)"),
                       default=10_000, help=f"random samples per function (default 10000, at most {VERIFY_MAX_N:,})")
        p.add_argument("--seed", type=_count(0), default=0)
        if name == "verify":
            p.add_argument("--json", type=_path, metavar="FILE", help="also write the result as JSON ('-': stdout)")
        else:
            p.add_argument("--results", type=_path, default=paths.RESULTS / "paper",
                           help="where the paper scenario's metrics and figures go (default ./results/paper)")
    p = add("embedded", check_commands.embedded,
            "cross-compile for the Cortex-M4F, size, stack, cost, and run the PIL test on QEMU")
    p.add_argument("--json", type=_path, metavar="FILE",
                   help="also write the result (sizes, stacks, cost table) as JSON")
    add("bench", bench_commands.bench, "benchmark the generated C against sympy's C printer and numpy (not a test)",
        out=paths.RESULTS / "bench")
    p = add("fuzz", check_commands.fuzz, "run the libFuzzer harnesses of verify/fuzz/ for a bounded time", params=False)
    p.add_argument("--seconds", type=_seconds, default=60.0, help="per target (default 60)")
    p.add_argument("--target", action="append", choices=("controller_step", "wrench_inverse"),
                   help="fuzz only this target (repeatable)")
    p.add_argument("--merge", action="store_true", help="add the new coverage to the committed corpus (checkout only)")
    p.add_argument("--write-seeds", action="store_true", help="rewrite the corpus's hand-made seeds first")


def _add_flight_commands(add) -> None:
    """The commands that fly scenarios: simulate, suite, servo, montecarlo, compare."""
    p = add("simulate", flight_commands.simulate,
            "run a closed-loop scenario with the generated C controller in the loop", params=False, out=True)
    p.add_argument("scenario", type=_path, help="scenario file (TOML, docs/scenarios.md)")
    p.add_argument("--law", choices=tuple(LAW_NAMES), help="override the scenario's law (paper: the paper's controller "
                   "exactly, every extension off)")
    p.add_argument("--strict", action="store_true", help="exit 1 when the paper's claims do not hold")
    add("suite", bench_commands.suite, "fly the scenario suite (scenarios/suite/) with each law; table and figure "
        "(a benchmark)", params=False, out=paths.RESULTS / "suite")
    add("servo", bench_commands.servo, "fly a heading turn with a lagging servo, servo-aware allocation against "
        "unaware (a benchmark)", params=False, out=paths.RESULTS / "servo")
    p = add("montecarlo", flight_commands.montecarlo,
            "closed-loop runs with the plant, disturbance and start perturbed, on Dask", params=False, out=True)
    p.add_argument("scenario", type=_path)
    p.add_argument("-n", type=_count(1, MONTECARLO_MAX_N, "the most runs whose records a campaign holds in "
                                       "memory (about 0.2 GB)"),
                   default=1000, help=f"number of runs (default 1000, at most {MONTECARLO_MAX_N:,})")
    p.add_argument("--seed", type=_count(0), default=0, help="campaign seed: run i draws from default_rng([seed, i])")
    p.add_argument("--spread", type=float, default=0.2,
                   help="relative perturbation of m, J, l, l3, k, in [0, 1) (default 0.2)")
    p.add_argument("--scheduler",
                   help="address of an existing Dask scheduler, tcp://host:port (default: a local cluster)")
    p.add_argument("--workers", type=_count(1), help="local cluster size (default: one process per core)")
    p.add_argument("--run", type=_count(0), help="replay only run RUN of the campaign, with figures")
    p = add("compare", flight_commands.compare, "run a scenario with each law (RISE, PD, the paper's); tabulate "
            "attitude errors", params=False, out=True)
    p.add_argument("scenario", type=_path)


def _error_report(args, error: str) -> None:
    """The --json report of a command that ended on an error: which command, ok false, the error."""
    path = getattr(args, "json", None)
    if path is None:
        return
    try:
        report(path, {"command": args.command, "ok": False, "error": error})
    except OutputError as exc:
        if str(exc) != error:  # not the error just said, of writing this report
            print(f"tririse: --json: {exc}", file=sys.stderr)


def _run(args) -> int:
    """The command's exit code, with every error said on stderr: bad input or output 2, Ctrl-C 130; a
    check's tool that failed 1, with its output; a bug 1, with its traceback (it is not the user's to fix,
    and must not be hidden)."""
    from tririse.toolchain.tools import ToolFailed

    try:
        return args.func(args)
    except (InputError, OutputError) as exc:
        error, code = str(exc), 2
    except ToolFailed as exc:  # a check's tool found something (a compile error, a cppcheck finding): the check failed
        error, code = str(exc), 1
    except OSError as exc:  # one the command did not name itself: a path of an argument
        error, code = f"{exc.filename or 'input/output'}: {exc.strerror or exc}", 2
    except Terminated:
        error, code = "terminated", 143
    except KeyboardInterrupt:
        error, code = "interrupted", 130
    except Exception as exc:  # noqa: BLE001 - a bug: said as such, with its traceback
        import traceback

        print(f"tririse: internal error (a bug in tririse, not in the input): {type(exc).__name__}: {exc}\n"
              "please report it with the command line; the traceback follows", file=sys.stderr)
        traceback.print_exc()
        error = f"internal error: {type(exc).__name__}: {exc}"
        _error_report(args, error)
        return 1
    print(f"tririse: {error}", file=sys.stderr, flush=True)
    _error_report(args, error)
    return code


class Terminated(KeyboardInterrupt):
    """SIGTERM, raised like Ctrl-C so that the same clean-up runs (the writer drops its staging)."""


_signalled: list[int] = []  # the signals received, also those a library swallowed (casadi polls SIGINT)


def _on_signal(signum, frame):
    _signalled.append(signum)
    raise Terminated() if signum == signal.SIGTERM else KeyboardInterrupt()


def main(argv: list[str] | None = None) -> int:
    """The command line's exit code: 0, 1 (a check failed, or a bug), 2 (bad input or output),
    130 (Ctrl-C) or 143 (SIGTERM)."""
    previous = {s: signal.signal(s, _on_signal) for s in (signal.SIGINT, signal.SIGTERM)} \
        if threading.current_thread() is threading.main_thread() else {}
    _signalled.clear()
    try:
        args = parser().parse_args(argv)
        code = _run(args)
        if _signalled and code not in (130, 143):  # the signal was caught below us: say it all the same
            raise Terminated() if signal.SIGTERM in _signalled else KeyboardInterrupt()
        return code
    except KeyboardInterrupt as exc:  # while parsing, or while reporting, or swallowed by a library
        terminated = isinstance(exc, Terminated) or signal.SIGTERM in _signalled
        print(f"tririse: {'terminated' if terminated else 'interrupted'}", file=sys.stderr)
        return 143 if terminated else 130
    finally:
        for s, handler in previous.items():
            # the command line's process exits now: a late signal must not kill it without a word (with
            # Python's handler back, a Ctrl-C after the commit died of SIGINT, its output whole)
            signal.signal(s, signal.SIG_IGN if argv is None else handler)


if __name__ == "__main__":
    sys.exit(main())
