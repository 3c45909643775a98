#!/usr/bin/env python3
"""Plots for `hbmpc eval` reports, from DIR/report_data.json (written by launcher/eval_report.cc).

    plots.py REPORT_DATA.json OUT_DIR

fig1_scores.png: HumanoidBench score (over its 1000-step episode) per task and method, median bar with the min-max range and every seed as a
dot, HumanoidBench's success bar and the best published RL score as reference lines.
fig3_walk_reward.png: per-step reward over time on Walk, median line and interquartile band over
seeds, one line per method (shaped vs hb).
estimation.png: runs on state_source: estimator, the first of each task: the estimate (dashed)
against the sim's truth (solid) over time — base height, forward velocity (world x), roll and pitch.
robustness_<perturbation>.png: per perturbation (the report's Robustness section), fall rate and
median score against its magnitude, one line per task (dashed: realtime). Needs Debian's
python3-matplotlib.
"""
import json
import math
import sys

import matplotlib

matplotlib.use("Agg")  # files only; no display on build machines
import matplotlib.pyplot as plt  # noqa: E402


def quantile(values, q):
    values = sorted(v for v in values if not math.isnan(v))
    if not values:
        return math.nan
    pos = q * (len(values) - 1)
    lo = int(pos)
    hi = min(lo + 1, len(values) - 1)
    return values[lo] + (pos - lo) * (values[hi] - values[lo])


def scores_figure(groups, path):
    tasks = list(dict.fromkeys(g["task"] for g in groups))
    fig, axes = plt.subplots(1, len(tasks), figsize=(4.5 * len(tasks), 4), squeeze=False)
    for ax, task in zip(axes[0], tasks):
        mine = [g for g in groups if g["task"] == task]
        for i, g in enumerate(mine):
            scores = g["scores"]
            med = quantile(scores, 0.5)
            ax.bar(i, med, color="C%d" % (0 if g["cost"] == "shaped" else 1), alpha=0.7)
            ax.errorbar(i, med, yerr=[[med - min(scores)], [max(scores) - med]], color="k",
                        capsize=4)
            ax.scatter([i] * len(scores), scores, color="k", s=8, zorder=3)
        if mine and mine[0]["bar"]:
            ax.axhline(mine[0]["bar"], color="g", linestyle="--", label="success bar")
        if mine and mine[0]["best_rl"]:
            ax.axhline(mine[0]["best_rl"], color="r", linestyle=":", label="best RL")
        ax.set_xticks(range(len(mine)))
        ax.set_xticklabels([g["method"] for g in mine], rotation=20, ha="right", fontsize=8)
        ax.set_title(task)
        ax.set_ylabel("score, first 1000 steps")
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def walk_reward_figure(groups, path):
    walk = [g for g in groups if g["task"] == "walk" and any(g["rewards"])]
    if not walk:
        return False
    fig, ax = plt.subplots(figsize=(7, 4))
    for i, g in enumerate(walk):
        length = max(len(r) for r in g["rewards"])
        dt = max(g["step_seconds"])
        # An episode that ended early (a fall) has no reward afterwards, not a zero one.
        padded = [list(r) + [math.nan] * (length - len(r)) for r in g["rewards"]]
        columns = list(zip(*padded))
        t = [k * dt for k in range(length)]
        ax.plot(t, [quantile(c, 0.5) for c in columns], color="C%d" % i, label=g["method"])
        ax.fill_between(t, [quantile(c, 0.25) for c in columns],
                        [quantile(c, 0.75) for c in columns], color="C%d" % i, alpha=0.25)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("reward per step")
    ax.set_title("Walk: median and interquartile band over seeds")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def robustness_figure(table, path):
    lines = [l for l in table["lines"]
             if l["points"] and all(p["magnitude"] is not None for p in l["points"])]
    if not lines:
        return False  # magnitudes that are not numbers have no axis to lie on
    fig, (falls, scores) = plt.subplots(1, 2, figsize=(10, 4))
    for i, line in enumerate(lines):
        x = [p["magnitude"] for p in line["points"]]
        style = dict(color="C%d" % i, marker="o", label=line["line"],
                     linestyle="--" if line["clock"] == "realtime" else "-")
        falls.plot(x, [p["fall_rate"] for p in line["points"]], **style)
        scores.plot(x, [p["median_score"] for p in line["points"]], **style)
    falls.set_ylabel("fall rate")
    falls.set_ylim(-0.05, 1.05)
    scores.set_ylabel("median episode score")
    scores.set_ylim(bottom=0)
    for ax in (falls, scores):
        ax.set_xlabel("%s (%s)" % (table["perturbation"], table["key"]))
        ax.legend(fontsize=8)
    fig.suptitle("Robustness: %s" % table["perturbation"])
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def estimation_figure(entries, path):
    entries = [e for e in entries if e["trace"].get("time")]
    if not entries:
        return False
    fig, axes = plt.subplots(3, len(entries), figsize=(5 * len(entries), 8), squeeze=False,
                             sharex="col")
    for col, entry in zip(range(len(entries)), entries):
        tr = entry["trace"]
        t = tr["time"]
        height, vx, tilt = axes[0][col], axes[1][col], axes[2][col]
        height.plot(t, tr["height_true"], color="C0", label="truth")
        height.plot(t, tr["height_estimate"], color="C1", linestyle="--", label="estimate")
        height.set_ylabel("base height (m)")
        height.set_title("%s (%s, run %s)" % (entry["task"], entry["method"], entry["run"]))
        vx.plot(t, tr["vx_true"], color="C0", label="truth")
        vx.plot(t, tr["vx_estimate"], color="C1", linestyle="--", label="estimate")
        vx.set_ylabel("base velocity x (m/s)")
        tilt.plot(t, tr["roll_true"], color="C0", label="roll, truth")
        tilt.plot(t, tr["roll_estimate"], color="C1", linestyle="--", label="roll, estimate")
        tilt.plot(t, tr["pitch_true"], color="C2", label="pitch, truth")
        tilt.plot(t, tr["pitch_estimate"], color="C3", linestyle="--", label="pitch, estimate")
        tilt.set_ylabel("roll, pitch (degrees)")
        tilt.set_xlabel("time (s)")
        for ax in (height, vx, tilt):
            ax.legend(fontsize=8)
    fig.suptitle("State estimate against the sim's truth")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return True


def main():
    if len(sys.argv) != 3:
        sys.exit("usage: plots.py REPORT_DATA.json OUT_DIR")
    with open(sys.argv[1]) as f:
        data = json.load(f)
    groups = data["groups"]
    if groups:
        scores_figure(groups, sys.argv[2] + "/fig1_scores.png")
        walk_reward_figure(groups, sys.argv[2] + "/fig3_walk_reward.png")
    for table in data.get("robustness", []):
        robustness_figure(table, sys.argv[2] + "/" + table["figure"])
    estimation_figure(data.get("estimation", []), sys.argv[2] + "/estimation.png")


if __name__ == "__main__":
    main()
