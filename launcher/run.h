#pragma once
// `hbmpc run`: one episode with every process on a bus of its own — start them, wait until each
// reports ready (the task manager waits for the others' heartbeats), run, stop them in order, and
// leave DIR/summary.json, DIR/scenario.yaml and DIR/logs/. The logger, started first and stopped
// last, leaves DIR/run.lcmlog and DIR/logger_stats.json; the summary gets one field of the
// launcher's own, `recording_complete`: false when the logger exited non-zero (it dropped events or
// failed a write) or there was no logger, with a warning naming the logger's log.
//
// In parts: every command line comes from the scenario alone (run_commands.h: pure, tested argv
// by argv), the progress line is progress_line.h, and run.cc starts, watches and stops what those
// describe. The planner's and the cost's settings are checked before anything starts by asking
// mpc_server itself (--check-config, mpc_server/check_config.h), so the launcher links no planner
// or cost code.

#include <string>

#include "scenario/scenario.h"

namespace hbmpc::launcher {

struct RunOptions {
  std::string out_dir;
  std::string bin_dir;  // where sim_server, mpc_server, task_manager live
  std::string lcm_url;  // the run's own bus
  std::string git_commit;
  bool progress = true;  // a live progress line on stderr
};

// Returns the exit code: 0 when the episode ran (a fall is a result; so is an incomplete recording,
// which `recording_complete` reports), 1 when it could not be carried out (a process died or timed
// out, or one of its executables is missing: nothing is started; the message says which and where
// its log or its path is).
// Throws ScenarioError, before creating anything, for a scene that does not compile; a scene, cost
// or cost parameter that does not fit the task; planner settings the planner refuses; a
// publish_every or plan_delay_steps the run cannot keep.
int RunScenario(const scenario::Scenario& scenario, const RunOptions& options);

}  // namespace hbmpc::launcher
