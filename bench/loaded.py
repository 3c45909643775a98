#!/usr/bin/python3
"""Realtime MPC beside other work on the same cores (issue 19, part 5): each seed of the realtime
scenarios (scenarios/TASK_realtime.yaml) run under a documented competing load, once per
configuration — without the realtime flags, with the planner's graceful degradation alone
(plan_budget_ms), with the flags (scheduling priority, memory locking), and with both — side by side, and optionally
once on the quiet machine for reference.

    bench/loaded.py [--tasks walk,push] [--seeds 505] [--push-seeds 0,1,2,3,4,5]
                    [--episode-seconds 0] [--load-procs N] [--viewer] [--quiet-baseline]
                    [--sim-priority fifo:60] [--planner-priority fifo:50]
                    [--task-manager-priority fifo:40] [--budget walk=30,push=12]
                    [--variant NAME=key=value[;key=value] ...] [--set key=value ...]
                    [--bin build/bin] [--out out/loaded] [--json bench/results/loaded-DATE.json]

The competing load: --load-procs busy processes (default: one per CPU this process may use), each
`python3 -c 'while True: pass'` at normal priority (nice 0, SCHED_OTHER, no affinity), started
before a configuration's runs and stopped after them; with --viewer also the live viewer
(`xvfb-run -a build/bin/viewer --lcm-url URL`, software-rendered) on each run's bus. A lab's
machine runs a viewer, a recorder (every run here records its log) and a compiler beside its
controller; the busy loops stand for the compiler.

Configurations (each a list of scenario overrides on top of --set):
  no_flags          the scenario as shipped;
  budget            plan_budget_ms alone (the task's --budget): the planner does less per
                    iteration when its plans take longer than that (mpc_server/degradation.h) —
                    what a lab without SCHED_FIFO has;
  resources         realtime_resources: the sim, planner and task manager at the given
                    priorities (SCHED_FIFO by default, the sim above the planner so that the
                    planner's busy threads never delay a physics step) and lock_memory: true;
  resources_budget  both.
--variant adds more. Where SCHED_FIFO is refused the processes fall back to nice and say so; the
granted resources of every process (summary.json's realtime_resources) are in the output.

The whole benchmark runs inside scripts/private-bus (it re-executes itself there), so the viewer
and every run share one private network namespace and no LCM traffic leaves the machine.

Per run: score, fell, success, real-time factor, plan latency p50/p95 (state published → first
physics step under its plan, measured by the sim), planner ms per iteration (median), plans made
at reduced effort and the granted resources. JSON on stdout and in --json.

Targets (issue 19): realtime Walk and Push beside a busy process on each core and the live viewer:
no fall; Push ≥ 5 of 6; plan latency p95 ≤ 20 ms.
"""

import argparse
import json
import os
import re
import shutil
import signal
import statistics
import subprocess
import sys
import time

LATENCY_P95_TARGET_MS = 20.0
HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)


def enter_private_bus():
    if os.environ.get("HBMPC_PRIVATE_BUS") == "1":
        return
    script = os.path.join(ROOT, "scripts", "private-bus")
    os.execv(script, [script, sys.executable, os.path.abspath(__file__)] + sys.argv[1:])


class Load:
    """The competing load: busy loops at normal priority, and optionally a viewer per run."""

    def __init__(self, procs):
        self.procs = procs
        self.busy = []

    def start(self):
        for _ in range(self.procs):
            # start_new_session: stopped by its own pid, never by name.
            self.busy.append(subprocess.Popen([sys.executable, "-c", "while True: pass"],
                                              start_new_session=True))
        time.sleep(0.5)  # running before the run starts

    def stop(self):
        for p in self.busy:
            p.kill()
            p.wait()
        self.busy = []


def bus_url(log_path, timeout_s=30.0):
    """The run's LCM URL, from mpc_server's start-up line ("..., bus udpm://...")."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            with open(log_path) as f:
                m = re.search(r"bus (udpm://\S+)", f.read())
            if m:
                return m.group(1)
        except FileNotFoundError:
            pass
        time.sleep(0.2)
    return None


def degraded_plans(log_path):
    """Plans per effort level from mpc_server's exit line, e.g. {"1.00": 900, "0.75": 40}."""
    try:
        with open(log_path) as f:
            m = re.search(r"degradation \(budget [\d.]+ ms\): plans (.*?); (\d+) steps down, "
                          r"(\d+) up", f.read())
    except FileNotFoundError:
        return None
    if not m:
        return None
    levels = {e: int(n) for n, e in re.findall(r"(\d+) at effort ([\d.]+)", m.group(1))}
    return {"plans_at_effort": levels, "steps_down": int(m.group(2)), "steps_up": int(m.group(3))}


def run(args, task, seed, tag, overrides, viewer):
    out = os.path.join(args.out, "runs", f"{task}-seed{seed}-{tag}")
    if os.path.exists(out):
        shutil.rmtree(out)
    cmd = [os.path.join(args.bin, "hbmpc"), "run",
           os.path.join(args.scenarios, f"{task}_realtime.yaml"), "--quiet",
           "--set", f"seed={seed}", "--out", out]
    if args.episode_seconds > 0:
        cmd += ["--set", f"episode_seconds={args.episode_seconds}"]
    for s in list(args.set) + list(overrides):
        cmd += ["--set", s]
    started = time.monotonic()
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    viewer_proc = None
    if viewer:
        url = bus_url(os.path.join(out, "logs", "mpc_server.log"))
        if url is None:
            print(f"{tag}: no bus URL in mpc_server.log, no viewer", file=sys.stderr)
        else:
            viewer_proc = subprocess.Popen(
                ["xvfb-run", "-a", os.path.join(args.bin, "viewer"), "--lcm-url", url],
                stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
    output, _ = proc.communicate()
    wall = time.monotonic() - started
    if viewer_proc is not None:
        os.killpg(viewer_proc.pid, signal.SIGTERM)  # xvfb-run and its viewer, by their group
        viewer_proc.wait()
    if proc.returncode != 0:
        sys.exit(f"{' '.join(cmd)} failed ({proc.returncode}):\n{output[-3000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    with open(os.path.join(out, "sim_summary.json")) as f:
        sim = json.load(f)
    return {
        "seed": seed, "score": summary["score"], "fell": summary["fell"],
        "success": summary["success"], "terminated_by": summary["terminated_by"],
        "realtime_factor": sim["realtime_factor"],
        "plan_latency_ms_p50": sim["plan_latency_ms_median"],
        "plan_latency_ms_p95": sim["plan_latency_ms_p95"],
        "stale_plan_fraction": sim["stale_plan_fraction"],
        "past_feedback_steps": sim.get("past_feedback_steps"),
        "planner_ms_median": summary["planner_ms_median"],
        "planner_iterations": summary["planner_iterations"],
        "degradation": degraded_plans(os.path.join(out, "logs", "mpc_server.log")),
        "realtime_resources": summary.get("realtime_resources"),
        "viewer": viewer_proc is not None, "wall_seconds": wall, "out": out,
    }


def summarize(task, runs):
    out = {
        "seeds": [r["seed"] for r in runs],
        "scores": [r["score"] for r in runs],
        "score_median": statistics.median(r["score"] for r in runs),
        "falls": sum(r["fell"] for r in runs),
        "plan_latency_ms_p50_median": statistics.median(r["plan_latency_ms_p50"] for r in runs),
        "plan_latency_ms_p95_median": statistics.median(r["plan_latency_ms_p95"] for r in runs),
        "realtime_factor_min": min(r["realtime_factor"] for r in runs),
    }
    if task == "push":
        out["successes"] = sum(r["success"] for r in runs)
    out["latency_target_met"] = out["plan_latency_ms_p95_median"] <= LATENCY_P95_TARGET_MS
    return out


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--tasks", default="walk,push")
    parser.add_argument("--seeds", default="505", help="Stand and Walk seeds")
    parser.add_argument("--push-seeds", default="0,1,2,3,4,5")
    parser.add_argument("--episode-seconds", type=float, default=0,
                        help="episode length (0: the protocol's; e.g. 10 for a quick check)")
    parser.add_argument("--load-procs", type=int, default=len(os.sched_getaffinity(0)),
                        help="busy processes (default: one per CPU this process may use)")
    parser.add_argument("--viewer", action="store_true",
                        help="also the live viewer on each loaded run's bus (xvfb-run)")
    parser.add_argument("--quiet-baseline", action="store_true",
                        help="also run the scenario as shipped without any load")
    parser.add_argument("--sim-priority", default="fifo:60")
    parser.add_argument("--planner-priority", default="fifo:50")
    parser.add_argument("--task-manager-priority", default="fifo:40")
    parser.add_argument("--budget", default="stand=12,walk=35,push=12",
                        help="plan_budget_ms per task for resources_budget (ms; on a quiet "
                             "machine realtime Stand and Push iterate in about 9 ms, Walk in "
                             "about 25)")
    parser.add_argument("--variant", action="append", default=[],
                        help="NAME=key=value[;key=value]: one more loaded configuration")
    parser.add_argument("--set", action="append", default=[],
                        help="scenario override for every run")
    parser.add_argument("--bin", default=os.path.join(ROOT, "build", "bin"))
    parser.add_argument("--scenarios", default=os.path.join(ROOT, "scenarios"))
    parser.add_argument("--out", default="out/loaded")
    parser.add_argument("--json", default=os.path.join(
        HERE, "results", time.strftime("loaded-%Y-%m-%d-%H%M%S.json")))
    args = parser.parse_args()
    if args.viewer and shutil.which("xvfb-run") is None:
        sys.exit("--viewer needs xvfb-run (Debian: xvfb)")
    if args.viewer and not os.path.exists(os.path.join(args.bin, "viewer")):
        sys.exit(f"--viewer needs {args.bin}/viewer (cmake --build build --target viewer)")
    enter_private_bus()
    os.makedirs(args.out, exist_ok=True)

    budgets = dict(kv.split("=") for kv in args.budget.split(",") if kv)
    resources = [f"realtime_resources.priority.sim={args.sim_priority}",
                 f"realtime_resources.priority.planner={args.planner_priority}",
                 f"realtime_resources.priority.task_manager={args.task_manager_priority}",
                 "realtime_resources.lock_memory=true"]
    budget = lambda task: [f"plan_budget_ms={budgets.get(task, '0')}"]
    configs = [("no_flags", lambda task: []), ("budget", budget),
               ("resources", lambda task: resources),
               ("resources_budget", lambda task: resources + budget(task))]
    for v in args.variant:
        name, _, sets = v.partition("=")
        if not name or not sets:
            sys.exit(f"--variant {v}: expected NAME=key=value[;key=value...]")
        configs.append((name, lambda task, s=sets.split(";"): s))

    load = Load(args.load_procs)
    report = {"bench": "loaded", "host_cpus": len(os.sched_getaffinity(0)),
              "started": time.strftime("%Y-%m-%dT%H:%M:%S%z"),
              "load": {"busy_processes": args.load_procs,
                       "busy_process": "python3 -c 'while True: pass' (nice 0, SCHED_OTHER)",
                       "viewer": args.viewer},
              "episode_seconds": args.episode_seconds, "overrides": args.set, "tasks": {}}
    for task in [t for t in args.tasks.split(",") if t]:
        seeds = [int(s) for s in (args.push_seeds if task == "push" else args.seeds).split(",")]
        entry = {"configs": {}}
        if args.quiet_baseline:
            runs = [run(args, task, seed, "quiet", [], False) for seed in seeds]
            entry["configs"]["quiet"] = {"overrides": [], "loaded": False,
                                         "summary": summarize(task, runs), "runs": runs}
        for name, overrides_of in configs:
            overrides = overrides_of(task)
            load.start()
            try:
                runs = []
                for seed in seeds:
                    r = run(args, task, seed, name, overrides, args.viewer)
                    runs.append(r)
                    print(f"{task} seed {seed} {name} (loaded): {r['score']:.1f}"
                          f"{' FELL' if r['fell'] else ''}, latency p50 "
                          f"{r['plan_latency_ms_p50']:.1f} p95 {r['plan_latency_ms_p95']:.1f} ms,"
                          f" rtf {r['realtime_factor']:.3f}", file=sys.stderr)
            finally:
                load.stop()
            entry["configs"][name] = {"overrides": overrides, "loaded": True,
                                      "summary": summarize(task, runs), "runs": runs}
        report["tasks"][task] = entry
    os.makedirs(os.path.dirname(os.path.abspath(args.json)), exist_ok=True)
    with open(args.json, "w") as f:
        json.dump(report, f, indent=1)
    print(json.dumps({t: {n: c["summary"] for n, c in e["configs"].items()}
                      for t, e in report["tasks"].items()}, indent=1))
    print(f"written {args.json}", file=sys.stderr)


if __name__ == "__main__":
    main()
