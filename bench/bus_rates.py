#!/usr/bin/env python3
"""Bus and log rates per channel (issue 18, point 4): runs short episodes with `hbmpc run` and reads
each run's `run.lcmlog` (every message of the run, as the logger recorded it) for bytes and
messages per second per channel, the largest message, and the log's size per second of sim time.

    bench/bus_rates.py [--bin build/bin] [--out out/bus-rates] [--realtime-seconds 20]
                       [--lockstep-seconds 2] [--case NAME ...] [--label before]
                       [--set KEY=VALUE ...]

Cases: stand_realtime, walk_realtime, push_realtime (the shipped realtime scenarios) and stand,
walk, push (lockstep), each seed 0, as long as the two --*-seconds say. Rates per wall second are
over the log's own span (first to last event), i.e. what the bus carried while the run went on; a
realtime run's wall second is a sim second. The script re-runs itself under scripts/private-bus,
so no LCM traffic leaves the machine. JSON on stdout and in OUT/bus_rates.json.
"""

import argparse
import json
import os
import struct
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
CASES = {
    "stand_realtime": "scenarios/stand_realtime.yaml",
    "walk_realtime": "scenarios/walk_realtime.yaml",
    "stand": "scenarios/stand.yaml",
    "walk": "scenarios/walk.yaml",
    "push": "scenarios/push.yaml",
    "push_realtime": "scenarios/push_realtime.yaml",
}
REALTIME = ("stand_realtime", "walk_realtime", "push_realtime")
SYNC = 0xEDA1DA01
HEADER = struct.Struct(">IqqII")  # sync, event number, utime, channel length, data length


def read_log(path):
    """Per channel: message count, data bytes, largest message; and the first and last utime."""
    channels, first, last = {}, None, None
    with open(path, "rb") as f:
        while True:
            head = f.read(HEADER.size)
            if len(head) < HEADER.size:
                break
            sync, _, utime, channel_len, data_len = HEADER.unpack(head)
            if sync != SYNC:
                raise SystemExit(f"{path}: bad sync word at offset {f.tell() - HEADER.size}")
            channel = f.read(channel_len).decode()
            f.seek(data_len, os.SEEK_CUR)
            c = channels.setdefault(channel, {"messages": 0, "bytes": 0, "largest_bytes": 0,
                                              "log_bytes": 0})
            c["messages"] += 1
            c["bytes"] += data_len
            c["largest_bytes"] = max(c["largest_bytes"], data_len)
            c["log_bytes"] += HEADER.size + channel_len + data_len
            first = utime if first is None else first
            last = utime
    return channels, first, last


def run_case(args, name):
    out = os.path.join(args.out, name)
    seconds = args.realtime_seconds if name in REALTIME else args.lockstep_seconds
    argv = [os.path.join(args.bin, "hbmpc"), "run", os.path.join(REPO, CASES[name]),
            "--set", "seed=0", "--set", f"episode_seconds={seconds}", "--out", out]
    for kv in args.set:
        argv += ["--set", kv]
    result = subprocess.run(argv, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if result.returncode != 0:
        raise SystemExit(f"{name}: hbmpc run exited {result.returncode}:\n{result.stdout[-2000:]}")
    with open(os.path.join(out, "summary.json")) as f:
        summary = json.load(f)
    log = os.path.join(out, "run.lcmlog")
    channels, first, last = read_log(log)
    wall = (last - first) / 1e6
    sim_seconds = summary["sim_seconds"]
    log_bytes = os.path.getsize(log)
    for c in channels.values():
        c["bytes_per_second"] = c["bytes"] / wall
        c["messages_per_second"] = c["messages"] / wall
        c["share_of_log"] = c["log_bytes"] / log_bytes
    bus = sum(c["bytes"] for c in channels.values())
    return {
        "scenario": CASES[name], "seed": 0, "episode_seconds": seconds,
        "score": summary["score"], "fell": summary["fell"],
        "sim_seconds": sim_seconds, "log_wall_seconds": wall,
        "bus_mb_per_second": bus / wall / 1e6,
        "log_mb": log_bytes / 1e6,
        "log_mb_per_sim_second": log_bytes / 1e6 / sim_seconds,
        "largest_plan_bytes": channels.get("HBMPC_PLAN", {}).get("largest_bytes", 0),
        "channels": dict(sorted(channels.items())),
    }


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    p.add_argument("--out", default=os.path.join(REPO, "out", "bus-rates"))
    p.add_argument("--realtime-seconds", type=float, default=20.0,
                   help="episode length of the realtime cases")
    p.add_argument("--lockstep-seconds", type=float, default=2.0,
                   help="episode length of the lockstep cases")
    p.add_argument("--case", action="append", choices=sorted(CASES), help="default: all")
    p.add_argument("--label", default="", help="recorded in the JSON (e.g. before, after)")
    p.add_argument("--set", action="append", default=[], help="KEY=VALUE for every case")
    args = p.parse_args()
    if os.environ.get("HBMPC_PRIVATE_BUS") != "1":
        private_bus = os.path.join(REPO, "scripts", "private-bus")
        os.execv(private_bus, [private_bus, sys.executable, os.path.abspath(__file__)] +
                 sys.argv[1:])
    os.makedirs(args.out, exist_ok=True)
    commit = subprocess.run(["git", "-C", REPO, "rev-parse", "--short", "HEAD"],
                            stdout=subprocess.PIPE, text=True).stdout.strip()
    report = {"benchmark": "bus_rates", "label": args.label, "commit": commit,
              "cases": {name: run_case(args, name) for name in (args.case or CASES)}}
    with open(os.path.join(args.out, "bus_rates.json"), "w") as f:
        json.dump(report, f, indent=2)
    print(json.dumps(report, indent=2))


if __name__ == "__main__":
    main()
