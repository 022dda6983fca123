#!/usr/bin/python3
"""Figures of `hexapod-bench precision --plot DIR` (docs/precision.md).

Reads DIR/precision_traces.csv and DIR/precision_crb.csv (written by the bench) and writes
DIR/precision_slew.png, precision_thermal.png, precision_wind.png,
precision_compensation.png and precision_crb.png. Debian's matplotlib (/usr/bin/python3).
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLOURS = {
    "decoupled": "#1f77b4",
    "decoupled_noise_delay": "#17becf",
    "decoupled_uncorrected": "#9467bd",
    "conventional": "#d62728",
    "corrected_conventional_k-": "#ff7f0e",
    "corrected_conventional_k+": "#bcbd22",
}
LABELS = {
    "decoupled": "decoupled (ideal length sensors)",
    "decoupled_noise_delay": "decoupled, 5 nm rms noise + 1 cycle delay",
    "decoupled_uncorrected": "decoupled, no sensor-temperature correction",
    "conventional": "conventional (motor encoders)",
    "corrected_conventional_k-": "corrected conventional, k_nom = 0.9 k",
    "corrected_conventional_k+": "corrected conventional, k_nom = 1.1 k",
}


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows, profile, variant, key):
    t, y = [], []
    for r in rows:
        if r["profile"] == profile and r["variant"] == variant:
            t.append(float(r["t_s"]))
            y.append(float(r[key]))
    return t, y


def variants(rows, profile):
    seen = []
    for r in rows:
        if r["profile"] == profile and r["variant"] not in seen:
            seen.append(r["variant"])
    return seen


def error_figure(rows, profile, title, xlabel_top, top_key, top_scale, out):
    fig, (ax0, ax1) = plt.subplots(2, 1, figsize=(10, 7.5), sharex=True,
                                   gridspec_kw={"height_ratios": [1, 2.2]})
    v0 = variants(rows, profile)[0]
    t, y = series(rows, profile, v0, top_key)
    ax0.plot(t, [v * top_scale for v in y], color="k")
    ax0.set_ylabel(xlabel_top)
    ax0.grid(True, alpha=0.3)
    ax0.set_title(title)
    for v in variants(rows, profile):
        t, e = series(rows, profile, v, "pos_err_um")
        ax1.semilogy(t, [max(x, 1e-4) for x in e], color=COLOURS.get(v), label=LABELS.get(v, v),
                     lw=1.2)
    ax1.axhline(0.1, color="grey", ls="--", lw=0.8)
    ax1.text(ax1.get_xlim()[0], 0.11, " 0.1 um", color="grey", fontsize=8)
    ax1.set_ylabel("platform position error (um, log)")
    ax1.set_xlabel("time (s)")
    ax1.grid(True, which="both", alpha=0.3)
    ax1.legend(fontsize=8, loc="center right")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def compensation_figure(rows, out):
    fig, axes = plt.subplots(3, 1, figsize=(10, 8), sharex=True)
    t, el = series(rows, "compensation", "decoupled", "elevation_deg")
    _, exp = series(rows, "compensation", "decoupled", "exposing")
    axes[0].plot(t, el, color="k")
    axes[0].set_ylabel("elevation (deg)")
    axes[0].set_title("Look-up compensation through a slew, an exposure and an off/on switch")
    for k, axis in enumerate(["y", "z"]):
        ax = axes[1 + k]
        _, a = series(rows, "compensation", "decoupled", f"applied_{axis}_um")
        _, m = series(rows, "compensation", "decoupled", f"model_{axis}_um")
        ax.plot(t, m, color="grey", ls="--", label="target: the model at the TelescopeState now (0 while switched off)")
        ax.plot(t, a, color="#1f77b4", label="applied to the demand")
        ax.set_ylabel(f"{axis} offset (um)")
        ax.legend(fontsize=8)
    for ax in axes:
        ax.grid(True, alpha=0.3)
        start = None
        for ti, ei in zip(t, exp):
            if ei and start is None:
                start = ti
            if not ei and start is not None:
                ax.axvspan(start, ti, color="gold", alpha=0.3, lw=0)
                start = None
    axes[2].set_xlabel("time (s); shaded: exposing (compensation frozen)")
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def crb_figure(rows, out):
    fig, (ax0, ax1) = plt.subplots(1, 2, figsize=(12, 4.8))
    idx = [int(r["pose"]) for r in rows]
    for k, (axis, unit) in enumerate([("x", "nm"), ("y", "nm"), ("z", "nm")]):
        b = [float(r[f"bound_{axis}_{unit}"]) for r in rows]
        m = [float(r[f"meas_{axis}_{unit}"]) for r in rows]
        c = ["#1f77b4", "#2ca02c", "#d62728"][k]
        ax0.plot(idx, b, color=c, ls="--", label=f"{axis}: Cramer-Rao bound")
        ax0.plot(idx, m, color=c, marker="o", ls="", ms=4, label=f"{axis}: estimator (measured)")
    ax0.set_xlabel("pose over the workspace (index; precision_crb.csv)")
    ax0.set_ylabel("position standard deviation (nm)")
    ax0.set_title("Pose from six sensors: estimator vs bound")
    ax0.grid(True, alpha=0.3)
    ax0.legend(fontsize=7, ncol=2)
    ax1.bar(idx, [float(r["ratio_max"]) for r in rows], color="#1f77b4")
    ax1.axhline(1.0, color="k", lw=0.8)
    ax1.axhline(1.1, color="grey", ls="--", lw=0.8)
    ax1.set_ylim(0.9, 1.15)
    ax1.set_xlabel("pose")
    ax1.set_ylabel("measured sd / bound, worst of 6 axes")
    ax1.set_title("Efficiency (1 = the bound; 5 nm quantisation adds ~4 %)")
    ax1.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)


def main():
    if len(sys.argv) != 2:
        print("usage: precision_plot.py DIR", file=sys.stderr)
        return 2
    d = sys.argv[1]
    rows = load(os.path.join(d, "precision_traces.csv"))
    error_figure(rows, "slew", "Holding a pose through an elevation slew at 2 deg/s (5000 kg)",
                 "elevation (deg)", "elevation_deg", 1.0, os.path.join(d, "precision_slew.png"))
    error_figure(rows, "thermal", "Actuators, structure and sensor bars 10 K colder (probes 0.1 K)",
                 "temperature change (K)", "dtemp_k", 1.0,
                 os.path.join(d, "precision_thermal.png"))
    error_figure(rows, "wind", "Wind on the payload (von Karman, 45 deg): total error; the keys "
                 "are the rms about the mean (the baselines carry a static offset)",
                 "elevation (deg)", "elevation_deg", 1.0, os.path.join(d, "precision_wind.png"))
    compensation_figure(rows, os.path.join(d, "precision_compensation.png"))
    crb_figure(load(os.path.join(d, "precision_crb.csv")), os.path.join(d, "precision_crb.png"))
    return 0


if __name__ == "__main__":
    sys.exit(main())
