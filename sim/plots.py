"""Figures of a closed-loop run, in the layout of the paper's Figs. 4-6, as PNG bytes.

PNG text is deterministic for fixed matplotlib and numpy versions: no timestamps or software tag.
"""
from __future__ import annotations

import io

import matplotlib

matplotlib.use("Agg")  # no display; selected before pyplot is imported
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tririse.core.layout import STATE

from .closed_loop import Run  # noqa: E402
from .metrics import ATTITUDE_BAND_DEG, ATTITUDE_FROM_S, position_error, true_attitude_error  # noqa: E402

_METADATA = {"Software": None}
_ATTITUDE_LABELS = ["$e_\\phi$ [deg]", "$e_\\theta$ [deg]", "$e_\\psi$ [deg]"]


def _png(fig) -> bytes:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata=_METADATA)
    plt.close(fig)
    return buf.getvalue()


def _stack(t, series, labels, title, band=None, zoom_from=None):
    """One row per entry of ``series`` (a list of (values, legend, style)); with ``zoom_from``, a
    second column repeats each row from that time on, scaled to it."""
    cols = 1 if zoom_from is None else 2
    fig, axes = plt.subplots(len(series), cols, sharex="col", squeeze=False,
                             figsize=(7.5 if cols == 1 else 10.5, 1.9 * len(series) + 0.6))
    windows = [np.ones(t.size, bool)] + ([t >= zoom_from] if cols == 2 else [])
    for row, (y, label) in enumerate(zip(series, labels, strict=True)):
        for col, window in enumerate(windows):
            ax = axes[row, col]
            for values, name, style in y:
                ax.plot(t[window], values[window], style, lw=0.9, label=name)
            if band is not None:
                for b in (-band, band):
                    ax.axhline(b, color="0.5", lw=0.6, ls=":")
            ax.grid(alpha=0.3)
            if col == 0:
                ax.set_ylabel(label)
            if len(y) > 1 and col == cols - 1:
                ax.legend(loc="upper right", fontsize=8)
    for col in range(cols):
        axes[-1, col].set_xlabel("t [s]")
    axes[0, 0].set_title(title)
    if cols == 2:
        axes[0, 1].set_title(f"from t = {zoom_from:g} s")
    fig.tight_layout()
    return _png(fig)


def attitude_errors(run: Run, title: str) -> bytes:
    """Fig. 4: e_phi, e_theta, e_psi [deg], with the paper's +-1 deg band."""
    e = np.degrees(run.field("e"))
    return _stack(run.t, [[(e[:, i], "", "-")] for i in range(3)], _ATTITUDE_LABELS, title,
                  band=ATTITUDE_BAND_DEG, zoom_from=ATTITUDE_FROM_S)


def position_errors(run: Run, title: str) -> bytes:
    """Fig. 5: e_x, e_y, e_z [m]."""
    e = position_error(run)
    return _stack(run.t, [[(e[:, i], "", "-")] for i in range(3)], ["$e_x$ [m]", "$e_y$ [m]", "$e_z$ [m]"], title)


def control_inputs(run: Run, title: str) -> bytes:
    """Fig. 6: rotor thrusts f1, f2, f3 [N] and the servo angle delta [deg]."""
    f, delta = run.field("f"), np.degrees(run.field("delta")[:, 0])
    return _stack(run.t, [[(f[:, 0], "$f_1$", "-"), (f[:, 1], "$f_2$", "--"), (f[:, 2], "$f_3$", "-")],
                          [(delta, "", "-")]], ["rotor thrust [N]", "servo $\\delta$ [deg]"], title)


def trajectory_3d(run: Run, title: str) -> bytes:
    xi = run.x[:, STATE["xi"]]
    fig = plt.figure(figsize=(6.5, 5.5))
    ax = fig.add_subplot(projection="3d")
    ax.plot(*run.reference[:, 0:3].T, "k--", lw=0.9, label="reference $\\xi_d$")
    ax.plot(*xi.T, "C0", lw=1.0, label="vehicle $\\xi$")
    ax.scatter(*xi[0], color="C3", s=15, label="start")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_zlabel("z [m]")
    ax.set_title(title)
    ax.legend(loc="upper left", fontsize=8)
    fig.tight_layout()
    return _png(fig)


def comparison(runs: dict[str, Run], title: str) -> bytes:
    """Attitude errors of several runs of one scenario overlaid (RISE against PD)."""
    names = list(runs)
    t = runs[names[0]].t
    series = [[(np.degrees(runs[n].field("e")[:, i]), n, "-") for n in names] for i in range(3)]
    return _stack(t, series, _ATTITUDE_LABELS, title, band=ATTITUDE_BAND_DEG, zoom_from=ATTITUDE_FROM_S)


def servo_comparison(runs: dict[str, Run], span: tuple[float, float], title: str) -> bytes:
    """True attitude errors [deg] of several runs of one scenario overlaid over the time span [s] (the
    servo-aware allocation against the unaware one, bench/servo.py)."""
    names = list(runs)
    styles = ["k:", "C3-", "C0-", "C2--"]
    series = [[(np.degrees(true_attitude_error(runs[n])[:, i]), n, styles[j % len(styles)])
               for j, n in enumerate(names)]
              for i in range(3)]
    t = runs[names[0]].t
    window = (t >= span[0]) & (t <= span[1])
    return _stack(t[window], [[(v[window], n, st) for v, n, st in row] for row in series], _ATTITUDE_LABELS, title)


def montecarlo_histogram(summary: dict) -> bytes:
    """Histogram of each run's max |attitude error| after 5 s [deg] (verify.montecarlo.summary),
    log-scaled, with the paper's bound."""
    errors = np.array([r["attitude_error_max_deg_after_5s"] for r in summary["results"]])
    finite = errors[np.isfinite(errors)]
    fig, ax = plt.subplots(figsize=(7, 4))
    if finite.size:
        lo, hi = max(finite.min(), 1e-4), max(finite.max(), 2 * ATTITUDE_BAND_DEG)
        ax.hist(finite, bins=np.geomspace(lo, hi * 1.01, 40), color="#4477aa")
        ax.set_xscale("log")
    ax.axvline(ATTITUDE_BAND_DEG, color="#cc3311", linestyle="--", label=f"±{ATTITUDE_BAND_DEG:g}° bound")
    failed = int(np.sum(~np.isfinite(errors)))
    ax.set_xlabel(f"max |attitude error| after {ATTITUDE_FROM_S:g} s [deg]")
    ax.set_ylabel("runs")
    ax.set_title(f"{summary['scenario']}: {summary['runs']} runs, ±{summary['perturbation']['spread']:.0%} plant, "
                 f"{summary['fraction_meeting_bound']:.1%} within the bound" + (f", {failed} failed" if failed else ""))
    ax.legend()
    fig.tight_layout()
    return _png(fig)


def suite_bars(names, late: dict, peak: dict, bounds, title: str) -> bytes:
    """One group of bars per case: each law's true attitude error after 5 s (bars) and over the
    run (markers), log scale, with the case's bound on the first (dashes)."""
    fig, ax = plt.subplots(figsize=(12, 4.8))
    x, width = np.arange(len(names)), 0.8 / len(late)
    for i, law in enumerate(late):
        at = x - 0.4 + width * (i + 0.5)
        ax.bar(at, np.maximum(late[law], 1e-4), width, label=f"{law.upper()} after 5 s", color=f"C{i}")
        ax.plot(at, np.maximum(peak[law], 1e-4), "v", color=f"C{i}", ms=4, label=f"{law.upper()} peak")
    for xi, b in zip(x, bounds, strict=True):
        if b is not None:
            ax.hlines(b, xi - 0.45, xi + 0.45, colors="k", linestyles="--", lw=0.8)
    ax.set_yscale("log")
    ax.set_xticks(x, names, rotation=60, ha="right", fontsize=8)
    ax.set_ylabel("attitude error [deg]")
    ax.set_title(title)
    ax.grid(alpha=0.3, axis="y")
    ax.legend(fontsize=7, ncol=3)
    fig.tight_layout()
    return _png(fig)
