#!/usr/bin/python3
"""Figures of a campaign (docs/campaign.md).

Usage:
    /usr/bin/python3 tools/plot_campaign.py OUT_DIR [--helix-experiment PATH]
                     [--controller NAME] [--config paper|flight]

OUT_DIR (e.g. out/campaign) holds summary.json and flights.csv. Writes into OUT_DIR:

    cdf_window_err.png         CDF of each run's error (max over axes of max |e|) per
                               controller/config, in 18-22 s (the last 10 s when no run
                               flew 18-22 s)
    err_vs_parameters.png      that error against each drawn parameter
    worst_run.png              the worst finite run (largest error; optionally of one
                               controller/config) re-flown alone with helix_experiment
                               from its command line, CSV logged: x, y, z against the
                               reference and the errors with the envelope
The re-flight goes to OUT_DIR/worst/. Without --helix-experiment no re-flight is made.
"""

import argparse
import csv
import json
import math
import os
import shlex
import subprocess
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PARAMETERS = ["motor_lag_ms", "mass_scale", "inertia_scale_x", "inertia_scale_y", "inertia_scale_z",
              "lift_coeff_scale", "lift_decay_per_s", "disturbance_frequency_scale", "disturbance_amplitude_scale",
              "wind_N", "gust_rms_N", "wind_step_time_s", "wind_step_N", "initial_offset_m"]


def number(text):
    return float(text) if text != "" else math.nan


def load_rows(out_dir):
    with open(os.path.join(out_dir, "flights.csv")) as f:
        return list(csv.DictReader(f))


def error_column(rows):
    """window_err_m when some run flew 18-22 s, else final_window_err_m."""
    if any(r["window_err_m"] != "" for r in rows):
        return "window_err_m", "max |e| in 18-22 s (m)"
    return "final_window_err_m", "max |e| in the last 10 s (m)"


def groups(summary):
    return [(c, k) for c in summary["controllers"] for k in summary["configs"]]


def style(summary, c, k):
    """One colour per controller, one line style per configuration (identical curves stay visible)."""
    colour = f"C{summary['controllers'].index(c)}"
    return {"color": colour, "linestyle": ["-", "--", ":"][summary["configs"].index(k) % 3]}


def plot_cdf(out_dir, summary, rows, column, label):
    fig, ax = plt.subplots(figsize=(8, 5))
    for c, k in groups(summary):
        values = sorted(v for v in (number(r[column]) for r in rows if r["controller"] == c and r["config"] == k)
                        if math.isfinite(v) and v > 0)
        if not values:
            continue
        n = len(values)
        ax.step(values, [(i + 1) / n for i in range(n)], where="post", label=f"{c} / {k}", **style(summary, c, k))
    ax.axvline(0.01, color="k", linestyle=":", linewidth=1, label="0.01 m")
    ax.set_xscale("log")
    ax.set_xlabel(label)
    ax.set_ylabel("fraction of runs")
    ax.set_title(f"campaign: {summary['runs']} draws, profile {summary['profile']}, seed {summary['seed']}")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    path = os.path.join(out_dir, "cdf_window_err.png")
    fig.savefig(path, dpi=120, bbox_inches="tight")
    plt.close(fig)
    print(path)


def plot_parameters(out_dir, summary, rows, column, label):
    cols = 4
    nrows = math.ceil(len(PARAMETERS) / cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(4 * cols, 3 * nrows), squeeze=False)
    for ax, parameter in zip(axes.flat, PARAMETERS):
        for c, k in groups(summary):
            sel = [r for r in rows if r["controller"] == c and r["config"] == k]
            xs = [number(r[parameter]) for r in sel]
            ys = [number(r[column]) for r in sel]
            pts = [(x, y) for x, y in zip(xs, ys) if math.isfinite(x) and math.isfinite(y) and y > 0]
            if pts:
                ax.scatter([p[0] for p in pts], [p[1] for p in pts], s=6, label=f"{c} / {k}")
        ax.set_yscale("log")
        ax.set_xlabel(parameter, fontsize=8)
        ax.tick_params(labelsize=7)
        ax.grid(True, alpha=0.3)
    for ax in list(axes.flat)[len(PARAMETERS):]:
        ax.axis("off")
    axes.flat[0].set_ylabel(label, fontsize=8)
    handles, labels = axes.flat[0].get_legend_handles_labels()
    fig.legend(handles, labels, loc="lower right", fontsize=8)
    fig.tight_layout()
    path = os.path.join(out_dir, "err_vs_parameters.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)


def worst_result(summary, column, controller, config):
    worst = None
    for d in summary["draws"]:
        for r in d["results"]:
            if not r["finite"] or (controller and r["controller"] != controller) or (config and r["config"] != config):
                continue
            per_axis = r[column]
            if per_axis is None:
                continue
            e = max(per_axis)
            if worst is None or e > worst[0]:
                worst = (e, d, r)
    return worst


def refly(helix, out_dir, draw, result):
    """The draw's command line, for the worst controller only, with a 200 Hz CSV."""
    words = shlex.split(draw["command_lines"][result["config"]])
    words[0] = helix
    words[words.index("--controllers") + 1] = result["controller"]
    worst_dir = os.path.join(out_dir, "worst")
    words += ["--log-every", "5", "--out", worst_dir]
    subprocess.run(words, check=True, stdout=subprocess.DEVNULL)
    precision = words[words.index("--precisions") + 1]
    return os.path.join(worst_dir, f"{result['controller']}_{precision}_feasible.csv"), " ".join(words[1:])


def plot_worst(out_dir, summary, column, helix, controller, config):
    worst = worst_result(summary, column, controller, config)
    if worst is None:
        print("plot_campaign: no finite run to re-fly", file=sys.stderr)
        return
    error, draw, result = worst
    csv_path, command = refly(helix, out_dir, draw, result)
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    t = [float(r["t_s"]) for r in rows]
    fig, axes = plt.subplots(2, 3, figsize=(15, 7), sharex=True)
    for i, axis in enumerate("xyz"):
        axes[0][i].plot(t, [float(r[f"{axis}_m"]) for r in rows], label=axis)
        axes[0][i].plot(t, [float(r[f"{axis}_ref_m"]) for r in rows], "--", label=f"{axis} ref")
        axes[0][i].set_ylabel(f"{axis} (m)")
        axes[0][i].legend(fontsize=8)
        axes[1][i].plot(t, [float(r[f"e{axis}_m"]) for r in rows], label=f"e{axis}")
        rho = [float(r[f"rho_{axis}_m"]) for r in rows]
        axes[1][i].plot(t, rho, "k:", linewidth=1, label="+-rho")
        axes[1][i].plot(t, [-v for v in rho], "k:", linewidth=1)
        axes[1][i].set_ylabel(f"e{axis} (m)")
        axes[1][i].set_xlabel("t (s)")
        axes[1][i].legend(fontsize=8)
        for ax in (axes[0][i], axes[1][i]):
            ax.grid(True, alpha=0.3)
    fig.suptitle(f"worst run: draw {draw['index']} (seed {draw['seed']}), {result['controller']} / "
                 f"{result['config']}, {column} {error:.3g} m, tumbled {result['tumbled']}", fontsize=10)
    fig.tight_layout()
    path = os.path.join(out_dir, "worst_run.png")
    fig.savefig(path, dpi=110)
    plt.close(fig)
    print(path)
    print(f"worst run re-flown: helix_experiment {command}")


def main():
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("out_dir")
    parser.add_argument("--helix-experiment", default="")
    parser.add_argument("--controller", default="")
    parser.add_argument("--config", default="")
    a = parser.parse_args()
    try:
        summary = json.load(open(os.path.join(a.out_dir, "summary.json")))
        rows = load_rows(a.out_dir)
    except (OSError, ValueError) as e:
        print(f"plot_campaign: {e}", file=sys.stderr)
        return 1
    column, label = error_column(rows)
    plot_cdf(a.out_dir, summary, rows, column, label)
    plot_parameters(a.out_dir, summary, rows, column, label)
    if a.helix_experiment:
        plot_worst(a.out_dir, summary, column, a.helix_experiment, a.controller, a.config)
    return 0


if __name__ == "__main__":
    sys.exit(main())
