#!/usr/bin/env python3
"""Soak benchmark (issue 8): a long realtime Walk with the extended protocol and direction changes,
all processes and the logger, reporting memory growth per process, message gaps and planner timing
drift. A benchmark, not a CI test: the default is 30 minutes of wall time.

    bench/soak.py [--minutes 30] [--rate 1.0] [--bin build/bin] [--out out/soak]

`hbmpc run` puts the processes in a private network namespace itself. Full speed by default, with
the planner settings of scenarios/walk_realtime.yaml (derivatives at every third knot); a rate
below 1 slows the sim's clock (sim seconds per wall second) for a slower machine. The episode
lasts minutes × 60 × rate seconds of sim time. The Walk goal turns every 30 s of sim time
(0°, 30°, 0°, −30°, ...). JSON on stdout and in OUT/soak.json.
"""

import argparse
import csv
import json
import os
import statistics
import subprocess
import sys
import time


def descendants(root):
    """Every live process below `root` (hbmpc enters its namespace and starts the others)."""
    children = {}
    for pid in filter(str.isdigit, os.listdir("/proc")):
        try:
            with open(f"/proc/{pid}/stat") as f:
                ppid = int(f.read().rsplit(")", 1)[1].split()[1])
            children.setdefault(ppid, []).append(int(pid))
        except (OSError, ValueError, IndexError):
            continue
    found, todo = [], [root]
    while todo:
        pid = todo.pop()
        found.append(pid)
        todo.extend(children.get(pid, []))
    return found


def rss_mb_by_process(root):
    """VmRSS (MB) of `root` and every process below it, by executable name."""
    found = {}
    for pid in descendants(root):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as f:
                name = os.path.basename(f.read().split(b"\0")[0].decode(errors="replace"))
            with open(f"/proc/{pid}/status") as f:
                for line in f:
                    if line.startswith("VmRSS:"):
                        found[name] = found.get(name, 0.0) + int(line.split()[1]) / 1024.0
        except (OSError, ValueError):
            continue
    return found


def schedule(sim_seconds):
    turns = [0, 30, 0, -30]
    entries, t, k = [], 0, 0
    while t < sim_seconds:
        entries.append(f"{t}:1:{turns[k % len(turns)]}")
        t += 30
        k += 1
    return ",".join(entries)


def planner_drift(csv_path):
    """Median iteration_ms over the first and the last tenth of the plans."""
    with open(csv_path) as f:
        ms = [float(row["iteration_ms"]) for row in csv.DictReader(f)]
    if len(ms) < 20:
        return None
    tenth = len(ms) // 10
    first, last = statistics.median(ms[:tenth]), statistics.median(ms[-tenth:])
    return {"plans": len(ms), "first_tenth_ms_median": first, "last_tenth_ms_median": last,
            "last_over_first": last / first}


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--minutes", type=float, default=30.0, help="wall time of the run")
    p.add_argument("--rate", type=float, default=1.0, help="sim seconds per wall second")
    p.add_argument("--bin", default="build/bin")
    p.add_argument("--out", default="out/soak")
    p.add_argument("--sample-seconds", type=float, default=10.0, help="memory sampling period")
    a = p.parse_args()

    out_dir = os.path.abspath(a.out)
    os.makedirs(out_dir, exist_ok=True)
    sim_seconds = round(a.minutes * 60 * a.rate / 0.02) * 0.02
    scenario = os.path.join(out_dir, "soak.yaml")
    with open(scenario, "w") as f:
        f.write("\n".join([
            "task: walk", "protocol: extended", f"episode_seconds: {sim_seconds:.2f}",
            "planner: ilqg", "cost: shaped", "clock: realtime", f"realtime_rate: {a.rate}",
            "planner_settings: {derivative_skip: 3}",
            "cost_parameters: {weight.walk: 40, walk.p: 0.2, walk.q: 2, weight.face_forward: 10,",
            "  face_forward.p: 0.2, face_forward.q: 2, goal.speed_offset: 0.15, weight.control: 1.0}",
            f"walk_schedule: '{schedule(sim_seconds)}'", ""]))
    run_dir = os.path.join(out_dir, "run")
    started = time.monotonic()
    child = subprocess.Popen([os.path.join(a.bin, "hbmpc"), "run", scenario, "--out", run_dir,
                              "--quiet"], stdout=subprocess.PIPE, stderr=subprocess.STDOUT)
    samples = []  # (wall s, {process: MB})
    while child.poll() is None:
        rss = rss_mb_by_process(child.pid)
        if rss:
            samples.append((time.monotonic() - started, rss))
        time.sleep(a.sample_seconds)
    output = child.stdout.read().decode(errors="replace")
    wall = time.monotonic() - started

    report = {"benchmark": "soak", "minutes": a.minutes, "realtime_rate": a.rate,
              "sim_seconds": sim_seconds, "wall_seconds": wall, "exit_code": child.returncode,
              "hbmpc_output_tail": output[-400:]}
    memory = {}
    # Skip the first sample: processes are still loading their models.
    steady = samples[1:] if len(samples) > 2 else samples
    for name in sorted({n for _, r in steady for n in r}):
        series = [(t, r[name]) for t, r in steady if name in r]
        memory[name] = {"first_mb": series[0][1], "last_mb": series[-1][1],
                        "max_mb": max(v for _, v in series),
                        "growth_mb": series[-1][1] - series[0][1],
                        "over_seconds": series[-1][0] - series[0][0]}
    report["memory"] = memory
    summary_path = os.path.join(run_dir, "summary.json")
    if os.path.exists(summary_path):
        with open(summary_path) as f:
            s = json.load(f)
        for key in ("score_per_1000", "fell", "terminated_by", "env_steps", "realtime_factor",
                    "planner_ms_median", "planner_ms_p95", "messages", "reward_steps_missed"):
            report[key] = s.get(key)
        report["message_gaps"] = {k: v for k, v in s.items() if "gap" in k}
    log = os.path.join(run_dir, "run.lcmlog")
    if os.path.exists(log):
        csv_dir = os.path.join(out_dir, "csv")
        subprocess.run([os.path.join(a.bin, "logger"), "export", log, "--out", csv_dir],
                       stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)
        status_csv = os.path.join(csv_dir, "HBMPC_PLANNER_STATUS.csv")
        if os.path.exists(status_csv):
            report["planner_drift"] = planner_drift(status_csv)
        check = subprocess.run([os.path.join(a.bin, "logger"), "check", log],
                               capture_output=True, text=True, check=False)
        report["log_check"] = {"exit_code": check.returncode, "verdict": check.stdout.strip()[-300:]}
    text = json.dumps(report, indent=2)
    print(text)
    with open(os.path.join(out_dir, "soak.json"), "w") as f:
        f.write(text + "\n")
    return 0 if child.returncode == 0 else 1


if __name__ == "__main__":
    sys.exit(main())
