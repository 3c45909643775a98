#!/usr/bin/env bash
# Logger throughput: sim_server (free clock, a state every physics step, 20 s of sim time) and the
# scripted planner on a bus the logger records; prints events/bytes written, drops and gaps, and
# how long `logger check` takes on the log. Run inside scripts/private-bus:
#   scripts/private-bus bench/logger_bench.sh [BIN_DIR] [OUT_DIR]
set -e
B=${1:-build/bin}; U='udpm://239.255.76.67:7901?ttl=0'; D=${2:-/tmp/logger_bench}; rm -rf $D; mkdir -p $D
$B/logger --lcm-url $U record $D/run.lcmlog --stats-json $D/stats.json 2>$D/logger.log & L=$!
sleep 0.5
$B/scripted_planner --lcm-url $U --mode constant 2>$D/planner.log & P=$!
sleep 0.3
t0=$(date +%s.%N)
$B/sim_server --lcm-url $U --scene stand --clock free --publish-every 1 --autostart --max-sim-seconds 20 > $D/sim.json 2>$D/sim.log
t1=$(date +%s.%N)
kill -TERM $P; sleep 0.3; kill -TERM $L; wait $L || true
python3 -c "print('wall', $t1 - $t0)"
python3 -c "
import json;s=json.load(open('$D/stats.json'));print({k:s[k] for k in ['events_written','bytes_written','dropped','sequence_gaps','queue_high_water']})"
ls -la $D/run.lcmlog
time $B/logger check $D/run.lcmlog
