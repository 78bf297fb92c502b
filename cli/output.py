"""What every command of the ``tririse`` command line shares: its messages, its --json report, its
output folder (refused before the work, written by the writer), and the folder of generated C."""
from __future__ import annotations

import sys
from pathlib import Path

from tririse.codegen.writer import preflight, write_tree
from tririse.codegen.writer_report import report_text, write_report
from tririse.core.inputs import InputError


def say(msg: str) -> None:
    print(msg, flush=True)


def warn(msg: str) -> None:
    print(f"tririse: warning: {msg}", file=sys.stderr, flush=True)


def report(path: Path | None, result: dict) -> None:
    """The machine-readable result of a command: into the file ``path`` ('-': standard output)."""
    if path is None:
        return
    if str(path) == "-":
        sys.stdout.write(report_text(result))
    else:  # replaces only an earlier report, never a file of the user's or of an output folder
        write_report(path, result)


def refuse_out(args) -> None:
    """Refuse --out before the work starts, as writing into it after the work would be refused."""
    preflight(args.out, args.keep_other_files, args.overwrite_edited)


def write(files: dict[str, str | bytes], args) -> None:
    write_tree(files, args.out, keep_other_files=args.keep_other_files, overwrite_edited=args.overwrite_edited)


def generated_c(folder: Path) -> Path:
    """``folder`` if it holds generated C; otherwise an InputError that says how to make it."""
    missing = [n for n in ("tricopter.h", "tricopter.c") if not (Path(folder) / n).is_file()]
    if missing:
        raise InputError(f"{folder}: no generated C ({', '.join(missing)} missing); make it with "
                         f"`tririse generate --out {folder}`, or name the folder with --generated")
    return Path(folder)


def harness(args):
    """The closed-loop harness compiled with the generated C of --generated."""
    from tririse.sim.closed_loop import Harness

    say(f"compiling {args.generated} with the closed-loop harness ...")
    return Harness(generated_c(args.generated))


def fmt(x, spec: str = ".4f") -> str:
    """``x`` formatted, or n/a for a figure that was not measured."""
    return "n/a" if x is None else format(x, spec)


def print_metrics(m: dict) -> None:
    """A flight's metrics (sim/metrics.py), over the steps flown."""
    settle = m["attitude_settle_time_s"]
    failed = ", ".join(f"{n} x {code}" for code, n in m["failed_steps"].items()) or "none"
    say(f"  flown: {m['steps_flown']} of {m['steps_planned']} steps"
        + ("" if m["completed"] else f", STOPPED at t = {m['stopped_at_s']:g} s (init: {m['init_status']})")
        + f"; failed steps: {failed}; every figure below is over the steps flown")
    say(f"  attitude error after 5 s: true max {fmt(m['true_attitude_error_max_deg_after_5s'])} deg, RMS "
        f"{fmt(m['true_attitude_error_rms_deg_after_5s'])} deg; as the controller sees it max "
        f"{fmt(m['attitude_error_max_deg_after_5s'])} deg; inside +-1 deg from "
        + (f"{settle:.2f} s" if settle is not None else "never"))
    say(f"  position error: RMS {fmt(m['position_error_rms_m'])} m, max after 10 s "
        f"{fmt(m['position_error_max_after_10s_m'])} m; tilt max {fmt(m['tilt_max_deg'], '.2f')} deg")
    say(f"  servo |delta| max {fmt(m['servo_delta_max_deg'], '.2f')} deg; rotor thrusts "
        f"{fmt(m['motor_thrust_min_N'], '.3f')} .. {fmt(m['motor_thrust_max_N'], '.3f')} N; "
        f"all finite: {m['all_finite']}")
    say(f"  command rates RMS: motors {fmt(m['motor_command_rate_rms_N_s'], '.3g')} N/s, servo "
        f"{fmt(m['servo_command_rate_rms_deg_s'], '.3g')} deg/s; saturated on "
        f"{fmt(m['saturated_fraction'] and 100 * m['saturated_fraction'], '.3g')} % of steps")
