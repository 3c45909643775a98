#!/usr/bin/env python3
"""Soak benchmark (issue 8): realtime Walk for a long time — extended protocol, the goal turning
every 30 s — with one sim_server, one mpc_server and one logger running throughout, reporting
memory growth per process, messages lost, planner timing drift and the log's check. A benchmark,
not a CI test: the default is 30 minutes of wall time at full speed.

    bench/soak.py [--minutes 30] [--rate 1.0] [--bin build/bin] [--out out/soak]
                  [--realtime-resources] [--plant-randomization JSON] [--disturbances JSON]

With --plant-randomization (plant/README.md's ranges as JSON) the sim draws its plant from each
episode's seed; with --disturbances (disturbances/README.md's keys as JSON) it pushes the robot.
Issue 19's lab soak, for example:

    bench/soak.py --minutes 10 --realtime-resources \
        --plant-randomization '{"friction": [0.6, 1.0], "payload": {"body": "torso_link", "mass": [0, 5]}}' \
        --disturbances '{"random_pushes": {"every": [10, 20], "impulse": 10, "duration": 0.1, "body": "pelvis"}}'

The processes are started here, as `hbmpc run` would start them, inside a private network
namespace (the script re-runs itself under scripts/private-bus). The episode is one task manager:
when an episode ends early (a fall), the next task manager starts the next episode (episode id
and seed one higher) on the same sim, planner and logger, for the time that is left — so the
long-lived processes see the whole soak whatever the controller does. Full speed uses the planner
settings of scenarios/walk_realtime.yaml (repeated here as PLANNER_FLAGS; `--setting` adds or
overrides one); a rate below 1 slows the sim's clock (sim seconds per
wall second) for a slower machine. JSON on stdout and in OUT/soak.json.
"""

import argparse
import json
import os
import signal
import subprocess
import sys
import time

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
URL = "udpm://239.255.76.67:7667?ttl=0"  # inside the private namespace
COST_PARAMETERS = {  # scenarios/walk_schedule.yaml's
    "weight.walk": 40, "walk.p": 0.2, "walk.q": 2, "weight.face_forward": 10,
    "face_forward.p": 0.2, "face_forward.q": 2, "goal.speed_offset": 0.15, "weight.control": 1.0}
# scenarios/walk_realtime.yaml's planner: keep the two in step.
PLANNER_FLAGS = ["--setting", "derivative_skip=3", "--setting", "contact_knots=1",
                 "--setting", "feedback_horizon=0.06", "--setting", "gain_horizon=0.015",
                 "--split-iteration"]
LONG_LIVED = ("sim_server", "mpc_server", "logger")


def rss_mb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1]) / 1024.0
    except OSError:
        return None
    return None


def schedule(sim_seconds):
    """The goal turns every 30 s of episode time: 0°, 30°, 0°, −30°, ... at 1 m/s."""
    turns = [0, 30, 0, -30]
    entries, t, k = [], 0, 0
    while t < sim_seconds:
        entries.append(f"{t}:1:{turns[k % len(turns)]}")
        t += 30
        k += 1
    return ",".join(entries)


def available_memory_bytes():
    with open("/proc/meminfo") as f:
        for line in f:
            if line.startswith("MemAvailable:"):
                return int(line.split()[1]) * 1024
    return 0


def start(argv, log_path):
    return subprocess.Popen(argv, stdout=open(log_path, "w"), stderr=subprocess.STDOUT)


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--minutes", type=float, default=30.0, help="wall time of the soak")
    p.add_argument("--rate", type=float, default=1.0, help="sim seconds per wall second")
    p.add_argument("--bin", default="build/bin")
    p.add_argument("--out", default="out/soak")
    p.add_argument("--setting", action="append", default=[],
                   help="planner setting KEY=VALUE on top of walk_realtime.yaml's (repeatable)")
    p.add_argument("--whole-iterations", action="store_true",
                   help="no split_iteration (walk_realtime.yaml before 2026-12-15's change)")
    p.add_argument("--realtime-resources", action="store_true",
                   help="SCHED_FIFO sim 60 > planner 50 > task manager 40 and locked memory "
                        "(realtime_resources/README.md), as a lab would run it")
    p.add_argument("--plant-randomization", default="",
                   help="sim_server --plant-randomization: the plant drawn per episode (JSON)")
    p.add_argument("--disturbances", default="",
                   help="sim_server --disturbances: pushes and kicks (JSON)")
    p.add_argument("--sample-seconds", type=float, default=10.0, help="memory sampling period")
    a = p.parse_args()
    if os.environ.get("HBMPC_PRIVATE_BUS") != "1":
        os.execv(os.path.join(REPO, "scripts", "private-bus"),
                 [os.path.join(REPO, "scripts", "private-bus"), sys.executable,
                  os.path.abspath(__file__)] + sys.argv[1:])

    out = os.path.abspath(a.out)
    logs = os.path.join(out, "logs")
    os.makedirs(logs, exist_ok=True)
    binary = lambda name: os.path.join(os.path.abspath(a.bin), name)
    log_path = os.path.join(out, "run.lcmlog")
    stats_path = os.path.join(out, "logger_stats.json")
    for path in (log_path, stats_path):
        if os.path.exists(path):
            os.remove(path)

    planner_flags = [f for f in PLANNER_FLAGS
                     if not (a.whole_iterations and f == "--split-iteration")]
    for setting in a.setting:
        planner_flags += ["--setting", setting]

    started = time.monotonic()
    deadline = started + a.minutes * 60
    procs = {
        "logger": start([binary("logger"), "--lcm-url", URL, "record", log_path,
                         "--stats-json", stats_path], os.path.join(logs, "logger.log")),
    }
    time.sleep(1.0)  # the logger first, so that it sees every message
    def resources(priority):
        return ["--priority", priority, "--lock-memory"] if a.realtime_resources else []

    procs["mpc_server"] = start(
        [binary("mpc_server"), "--lcm-url", URL, "--scene", "walk", "--planner", "ilqg", "--mode",
         "realtime", "--threads", "2", "--task", "walk", "--cost", "shaped"] + planner_flags +
        resources("fifo:50"), os.path.join(logs, "mpc_server.log"))
    procs["sim_server"] = start(
        [binary("sim_server"), "--lcm-url", URL, "--scene", "walk", "--clock", "realtime",
         "--realtime-rate", str(a.rate), "--publish-every", "1", "--summary-json",
         os.path.join(out, "sim_summary.json")] + resources("fifo:60") +
        (["--plant-randomization", a.plant_randomization] if a.plant_randomization else []) +
        (["--disturbances", a.disturbances] if a.disturbances else []),
        os.path.join(logs, "sim_server.log"))

    samples = []  # (wall s, {process: MB})
    episodes = []
    next_sample = 0.0
    episode_id = 1
    while time.monotonic() < deadline - 5.0:
        sim_seconds = round((deadline - time.monotonic()) * a.rate / 0.02) * 0.02
        summary_path = os.path.join(out, f"episode-{episode_id}.json")
        argv = [binary("task_manager"), "--lcm-url", URL, "--task", "walk", "--scene", "walk",
                "--protocol", "extended", "--episode-seconds", f"{sim_seconds:.2f}",
                "--episode-id", str(episode_id), "--seed", str(episode_id - 1),
                "--cost", "shaped", "--clock", "realtime", "--wait-for", "sim_server,mpc_server",
                "--summary-json", summary_path, "--walk-schedule", schedule(sim_seconds)]
        argv += resources("fifo:40")
        for name, value in COST_PARAMETERS.items():
            argv += ["--cost-param", f"{name}={value}"]
        manager = start(argv, os.path.join(logs, f"task_manager-{episode_id}.log"))
        while manager.poll() is None:
            now = time.monotonic() - started
            if now >= next_sample:
                rss = {name: rss_mb(proc.pid) for name, proc in procs.items()}
                rss["task_manager"] = rss_mb(manager.pid)
                samples.append((now, rss))
                next_sample = now + a.sample_seconds
            if any(procs[name].poll() is not None for name in LONG_LIVED):
                manager.send_signal(signal.SIGTERM)
            if time.monotonic() > deadline + 60:
                manager.send_signal(signal.SIGTERM)
            time.sleep(0.5)
        episode = {"episode_id": episode_id, "exit_code": manager.returncode}
        if os.path.exists(summary_path):
            with open(summary_path) as f:
                s = json.load(f)
            for key in ("sim_seconds", "env_steps", "score_per_1000", "fell", "fall_time",
                        "terminated_by", "realtime_factor", "planner_ms_median", "planner_ms_p95",
                        "planner_ms_median_first_tenth", "planner_ms_median_last_tenth",
                        "state_gaps", "reward_steps_missed", "disturbances"):
                episode[key] = s.get(key)
        episodes.append(episode)
        print(json.dumps(episode), file=sys.stderr, flush=True)
        if any(procs[name].poll() is not None for name in LONG_LIVED) or manager.returncode != 0:
            break
        episode_id += 1

    alive_at_end = {name: procs[name].poll() is None for name in LONG_LIVED}
    for name in ("mpc_server", "sim_server", "logger"):  # the logger last: it drains and closes
        procs[name].send_signal(signal.SIGTERM)
        try:
            procs[name].wait(timeout=30)
        except subprocess.TimeoutExpired:
            procs[name].kill()
    wall = time.monotonic() - started

    report = {"benchmark": "soak", "minutes": a.minutes, "realtime_rate": a.rate,
              "planner_flags": planner_flags,
              "plant_randomization": json.loads(a.plant_randomization or "null"),
              "disturbances": json.loads(a.disturbances or "null"),
              "wall_seconds": wall, "alive_at_end": alive_at_end,
              "exit_codes": {name: procs[name].returncode for name in LONG_LIVED}}
    report["episodes"] = episodes
    report["sim_seconds"] = sum(e.get("sim_seconds") or 0 for e in episodes)
    report["falls"] = sum(1 for e in episodes if e.get("fell"))
    steps = sum(e.get("env_steps") or 0 for e in episodes)
    report["score_per_1000_overall"] = (
        sum((e.get("score_per_1000") or 0) * (e.get("env_steps") or 0) for e in episodes) / steps
        if steps else None)
    report["disturbances_applied"] = sum((e.get("disturbances") or {}).get("applied", 0)
                                         for e in episodes)
    report["falls_within_3s_of_a_disturbance"] = sum(
        (e.get("disturbances") or {}).get("falls_within_3s", 0) for e in episodes)
    sim_summary = os.path.join(out, "sim_summary.json")
    if os.path.exists(sim_summary):
        with open(sim_summary) as f:
            sim = json.load(f)
        for key in ("plant", "plants", "disturbances"):
            if key in sim:
                report["sim_" + key] = sim[key]
    report["state_gaps"] = sum(e.get("state_gaps") or 0 for e in episodes)
    report["reward_steps_missed"] = sum(e.get("reward_steps_missed") or 0 for e in episodes)
    memory = {}
    steady = samples[1:] if len(samples) > 2 else samples  # the first: models still loading
    for name in LONG_LIVED:
        series = [(t, r[name]) for t, r in steady if r.get(name) is not None]
        if series:
            memory[name] = {"first_mb": series[0][1], "last_mb": series[-1][1],
                            "max_mb": max(v for _, v in series),
                            "growth_mb": series[-1][1] - series[0][1],
                            "over_seconds": series[-1][0] - series[0][0]}
    tm = [r["task_manager"] for _, r in samples if r.get("task_manager") is not None]
    if tm:
        memory["task_manager (per episode, largest)"] = {"max_mb": max(tm)}
    report["memory"] = memory
    if os.path.exists(stats_path):
        with open(stats_path) as f:
            report["logger_stats"] = json.load(f)
    if os.path.exists(log_path):
        # The log's own check reads the whole log into memory (about twice its size): at full
        # speed the log grows by ~5 MB/s, so it is checked only where it fits comfortably. The
        # recorder's own counts (logger_stats: dropped, sequence gaps per stream) cover it anyway.
        report["log_bytes"] = os.path.getsize(log_path)
        if report["log_bytes"] * 3 < available_memory_bytes():
            check = subprocess.run([binary("logger"), "check", log_path], capture_output=True,
                                   text=True, check=False)
            report["log_check"] = {"exit_code": check.returncode,
                                   "verdict": check.stdout.strip()[-600:]}
        else:
            report["log_check"] = "skipped: the log is over a third of the available memory"
    firsts = [e["planner_ms_median_first_tenth"] for e in episodes
              if e.get("planner_ms_median_first_tenth")]
    lasts = [e["planner_ms_median_last_tenth"] for e in episodes
             if e.get("planner_ms_median_last_tenth")]
    if firsts and lasts:
        report["planner_drift"] = {"first_tenth_of_first_episode_ms": firsts[0],
                                   "last_tenth_of_last_episode_ms": lasts[-1],
                                   "last_over_first": lasts[-1] / firsts[0]}
    text = json.dumps(report, indent=2)
    print(text)
    with open(os.path.join(out, "soak.json"), "w") as f:
        f.write(text + "\n")
    ok = all(alive_at_end.values()) and all(e["exit_code"] == 0 for e in episodes)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
