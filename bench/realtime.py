#!/usr/bin/python3
"""Realtime benchmark (issue 7): Stand, Walk and Push planned in real time on this machine, each
seed run twice side by side in one invocation — realtime and lockstep — for the full HumanoidBench
episode, so that the realtime score is quoted as a fraction of the same seed's lockstep score.

    bench/realtime.py [--tasks stand,walk,push] [--seeds 0,1,2] [--push-seeds 0,1,2,3,4,5]
                      [--frontier-rates 0.25,0.5] [--frontier-seeds 0] [--bin build/bin]
                      [--out out/realtime] [--set key=value ...]
                      [--variant NAME=key=value[;key=value] ...]

Realtime runs use scenarios/TASK_realtime.yaml, the lockstep references scenarios/TASK.yaml.

Per realtime run: score and fall, real-time factor, plan latency percentiles (state published →
first physics step under the answering plan, measured by the sim), planner iterations per wall
second, the fraction of physics steps that ran on a plan answering a state older than one planning
step (15 ms), and the latency compensation the planner applied. `--frontier-rates` adds realtime
runs at slower sim clocks (more planner iterations per sim second) and plots score against
real-time factor: the frontier to quote when a target is out of reach (`--replot` redraws it from
OUT/realtime.json; the plot needs Debian's python3-matplotlib, hence /usr/bin/python3 above, not
whichever python3 comes first on PATH). `hbmpc run` puts each run
in a private network namespace itself. JSON on stdout and in OUT/realtime.json (+ frontier.png).

Targets (issue 7): Stand ≥ 95 % of lockstep and Walk ≥ 90 %, no fall, at real-time factor ≥ 1.0;
Push succeeds on ≥ 5 of 6 seeds; plan latency p95 ≤ 15 ms.
"""

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import time

TARGET_RATIO = {"stand": 0.95, "walk": 0.90}
LATENCY_P95_TARGET_MS = 15.0
RTF_TARGET = 0.99  # ≥ 1.0 up to the sim's pacing jitter (it reports 0.999x when on time)


def run(args, task, seed, clock, rate, tag, overrides=()):
    out = os.path.join(args.out, "runs", f"{task}-seed{seed}-{tag}")
    # Realtime runs use the task's realtime scenario (its cost, cheaper planner settings); the
    # lockstep reference is the task's own scenario, the project's best lockstep result.
    scenario = f"{task}_realtime.yaml" if clock == "realtime" else f"{task}.yaml"
    cmd = [os.path.join(args.bin, "hbmpc"), "run", os.path.join(args.scenarios, scenario),
           "--set", f"seed={seed}", "--set", f"clock={clock}", "--out", out]
    if clock == "realtime":
        cmd += ["--set", f"realtime_rate={rate}"]
    for s in list(args.set) + list(overrides):
        cmd += ["--set", s]
    started = time.monotonic()
    done = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    wall = time.monotonic() - started
    if done.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({done.returncode}):\n{done.stdout[-3000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    result = {
        "clock": clock, "seed": seed, "score": summary["score"], "fell": summary["fell"],
        "success": summary["success"], "terminated_by": summary["terminated_by"],
        "wall_seconds": wall, "out": out,
    }
    if clock == "realtime":
        with open(os.path.join(out, "sim_summary.json")) as f:
            sim = json.load(f)
        prediction = planner_prediction_ms(args.bin, out)
        result.update({
            "realtime_rate": rate,
            "realtime_factor": sim["realtime_factor"],
            "plan_latency_ms_p50": sim["plan_latency_ms_median"],
            "plan_latency_ms_p95": sim["plan_latency_ms_p95"],
            "plan_latency_ms_p99": sim["plan_latency_ms_p99"],
            "stale_plan_fraction": sim["stale_plan_fraction"],
            "plan_age_ms_mean": sim["plan_age_ms_mean"],
            "fallback_steps": sim["fallback_steps"],
            "plans_applied": sim["plans_applied"],
            "planner_iterations": summary["planner_iterations"],
            "iterations_per_second": summary["planner_iterations"] / summary["wall_seconds"],
            "planner_ms_median": summary["planner_ms_median"],
            "state_prediction_ms_median": prediction,
        })
    return result


def planner_prediction_ms(bin_dir, out):
    """Median latency compensation (sim ms) over the run's planner status messages, from its log."""
    csv_dir = os.path.join(out, "csv")
    subprocess.run([os.path.join(bin_dir, "logger"), "export", os.path.join(out, "run.lcmlog"),
                    "--out", csv_dir], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                   check=True)
    with open(os.path.join(csv_dir, "HBMPC_PLANNER_STATUS.csv")) as f:
        values = [float(r["state_prediction_ms"]) for r in csv.DictReader(f)]
    return statistics.median(values) if values else 0.0


def summarize(task, pairs):
    realtime = [p["realtime"] for p in pairs]
    ratios = [p["ratio"] for p in pairs]
    out = {
        "seeds": [p["seed"] for p in pairs],
        "realtime_scores": [r["score"] for r in realtime],
        "lockstep_scores": [p["lockstep"]["score"] for p in pairs],
        "ratio_median": statistics.median(ratios), "ratio_min": min(ratios),
        "falls": sum(r["fell"] for r in realtime),
        "realtime_factor_min": min(r["realtime_factor"] for r in realtime),
        "plan_latency_ms_p95_median": statistics.median(r["plan_latency_ms_p95"] for r in realtime),
        "plan_latency_ms_p50_median": statistics.median(r["plan_latency_ms_p50"] for r in realtime),
        "iterations_per_second_median":
            statistics.median(r["iterations_per_second"] for r in realtime),
        "stale_plan_fraction_median": statistics.median(r["stale_plan_fraction"] for r in realtime),
    }
    rtf_ok = out["realtime_factor_min"] >= RTF_TARGET
    if task == "push":
        successes = sum(r["success"] for r in realtime)
        out["successes"] = successes
        out["lockstep_successes"] = sum(p["lockstep"]["success"] for p in pairs)
        out["target_met"] = rtf_ok and successes >= (5 * len(pairs) + 5) // 6
    else:
        out["target_met"] = rtf_ok and out["falls"] == 0 and out["ratio_min"] >= TARGET_RATIO[task]
    out["latency_target_met"] = out["plan_latency_ms_p95_median"] <= LATENCY_P95_TARGET_MS
    return out


def plot_frontier(frontier, path):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib missing: no frontier plot", file=sys.stderr)
        return False
    # Push is judged by success, which a score ratio shows poorly: a panel of its own.
    push = [p for p in frontier.get("push", []) if p.get("success") is not None]
    fig, axes = plt.subplots(1, 2 if push else 1, figsize=(11 if push else 6, 4), squeeze=False)
    ax = axes[0][0]
    for task, points in frontier.items():
        xs = [p["realtime_factor"] for p in points]
        ys = [p["ratio"] for p in points]
        dots, = ax.plot(xs, ys, "o", label=task, alpha=0.7)
        by_rate = {}
        for p in points:
            by_rate.setdefault(p["realtime_rate"], []).append(p)
        rates = sorted(by_rate)
        ax.plot([statistics.median(q["realtime_factor"] for q in by_rate[r]) for r in rates],
                [statistics.median(q["ratio"] for q in by_rate[r]) for r in rates], "-",
                color=dots.get_color())
    ax.axvline(1.0, color="grey", lw=0.8, ls="--")
    ax.set_xlabel("real-time factor (sim s per wall s)")
    ax.set_ylabel("realtime score / lockstep score (same seed)")
    ax.set_title("Realtime MPC on this machine: score against speed")
    ax.legend()
    if push:
        ax = axes[0][1]
        by_rate = {}
        for p in push:
            by_rate.setdefault(p["realtime_rate"], []).append(p)
        rates = sorted(by_rate)
        xs = [statistics.median(q["realtime_factor"] for q in by_rate[r]) for r in rates]
        ys = [sum(q["success"] for q in by_rate[r]) / len(by_rate[r]) for r in rates]
        ax.plot(xs, ys, "o-")
        for x, y, r in zip(xs, ys, rates):
            n = len(by_rate[r])
            ax.annotate(f"{round(y * n)}/{n}", (x, y), textcoords="offset points", xytext=(6, 6))
        ax.axhline(5 / 6, color="grey", lw=0.8, ls=":")
        ax.axvline(1.0, color="grey", lw=0.8, ls="--")
        ax.set_ylim(0, 1.05)
        ax.set_xlabel("real-time factor (sim s per wall s)")
        ax.set_ylabel("Push: fraction of seeds that succeed")
        ax.set_title("Push (sampling): success against speed (target 5/6 dotted)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    return True


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    here = os.path.dirname(os.path.abspath(__file__))
    parser.add_argument("--tasks", default="stand,walk,push")
    parser.add_argument("--seeds", default="0,1,2", help="Stand and Walk seeds")
    parser.add_argument("--push-seeds", default="0,1,2,3,4,5")
    parser.add_argument("--frontier-rates", default="",
                        help="extra realtime rates (sim s per wall s) for the frontier plot")
    parser.add_argument("--frontier-seeds", default="0",
                        help="seeds (of each task's) that also run at the frontier rates")
    parser.add_argument("--bin", default=os.path.join(here, "..", "build", "bin"))
    parser.add_argument("--scenarios", default=os.path.join(here, "..", "scenarios"))
    parser.add_argument("--out", default="out/realtime")
    parser.add_argument("--variant", action="append", default=[],
                        help="NAME=key=value[;key=value]: also run every seed in realtime with "
                             "these overrides, right after the scenario's own realtime run "
                             "(a before/after comparison in one run)")
    parser.add_argument("--set", action="append", default=[],
                        help="scenario override for every run (e.g. planner_settings.derivative_skip=1)")
    parser.add_argument("--replot", action="store_true",
                        help="only redraw OUT/frontier.png from OUT/realtime.json")
    args = parser.parse_args()
    os.makedirs(args.out, exist_ok=True)
    if args.replot:
        with open(os.path.join(args.out, "realtime.json")) as f:
            saved = json.load(f)
        sys.exit(0 if plot_frontier(saved["frontier"], os.path.join(args.out, "frontier.png"))
                 else 1)
    rates = [1.0] + [float(r) for r in args.frontier_rates.split(",") if r]
    report = {"bench": "realtime", "host_cpus": os.cpu_count(), "overrides": args.set,
              "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"), "tasks": {}}
    frontier = {}
    variants = {}
    for v in args.variant:
        name, _, sets = v.partition("=")
        if not name or not sets:
            sys.exit(f"--variant {v}: expected NAME=key=value[;key=value...]")
        variants[name] = sets.split(";")
    for task in [t for t in args.tasks.split(",") if t]:
        seeds = [int(s) for s in (args.push_seeds if task == "push" else args.seeds).split(",")]
        pairs = []
        variant_pairs = {name: [] for name in variants}
        for seed in seeds:
            lockstep = run(args, task, seed, "lockstep", 1.0, "lockstep")
            frontier_seed = str(seed) in args.frontier_seeds.split(",")
            # The scenario's own realtime run, each variant right after it (side by side), then
            # the frontier rates.
            configs = [("realtime", 1.0, [])] + [(n, 1.0, o) for n, o in variants.items()]
            if frontier_seed:
                configs += [("realtime", r, []) for r in rates[1:]]
            for name, rate, overrides in configs:
                tag = f"{name}{rate:g}"
                realtime = run(args, task, seed, "realtime", rate, tag, overrides)
                ratio = realtime["score"] / lockstep["score"] if lockstep["score"] > 0 else 0.0
                print(f"{task} seed {seed} {name} rate {rate:g}: realtime {realtime['score']:.1f}"
                      f"{' FELL' if realtime['fell'] else ''} vs lockstep {lockstep['score']:.1f}"
                      f" ({ratio:.3f}), rtf {realtime['realtime_factor']:.3f}, latency p95"
                      f" {realtime['plan_latency_ms_p95']:.1f} ms, "
                      f"{realtime['iterations_per_second']:.1f} it/s", file=sys.stderr)
                pair = {"seed": seed, "lockstep": lockstep, "realtime": realtime, "ratio": ratio}
                if name != "realtime":
                    variant_pairs[name].append(pair)
                    continue
                frontier.setdefault(task, []).append(
                    {"seed": seed, "realtime_rate": rate, "ratio": ratio,
                     "realtime_factor": realtime["realtime_factor"],
                     "success": realtime["success"], "fell": realtime["fell"]})
                if rate == 1.0:
                    pairs.append(pair)
                else:
                    report.setdefault("frontier_runs", []).append(dict(pair, task=task))
        report["tasks"][task] = {
            "summary": summarize(task, pairs), "runs": pairs,
            "variants": {n: {"overrides": variants[n], "summary": summarize(task, p), "runs": p}
                         for n, p in variant_pairs.items()}}
    report["frontier"] = frontier
    if len(rates) > 1:
        report["frontier_plot"] = os.path.join(args.out, "frontier.png")
        if not plot_frontier(frontier, report["frontier_plot"]):
            del report["frontier_plot"]
    with open(os.path.join(args.out, "realtime.json"), "w") as f:
        json.dump(report, f, indent=1)
    print(json.dumps({t: dict({"realtime": v["summary"]},
                               **{n: w["summary"] for n, w in v["variants"].items()})
                      for t, v in report["tasks"].items()}, indent=1))


if __name__ == "__main__":
    main()
