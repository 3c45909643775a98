#pragma once
// `logger resim`: the determinism check of the whole stack. A fresh sim_server (lockstep, waiting
// for acknowledgements like a launched run) is reset with the log's RESET command and answered at
// every boundary with what the logged run answered the same physics step with — the commands the
// task manager sent there (re-spawned targets), then the logged plan(s), then an acknowledgement.
// Every state it publishes is compared bit for bit (time, qpos, qvel, act, ctrl, mocap, sensordata)
// with the logged state of the same physics step.
//
// Plans answering states between boundaries (a free-running planner) are not replayed; when the
// logged sim stepped under one, the log cannot be re-simulated exactly and resim says so.

#include <cstdint>
#include <string>

#include "bus/channels.h"
#include "logger/decoded_log.h"

namespace hbmpc::logger {

struct ResimOptions {
  std::string sim_server;  // path of the executable
  std::string lcm_url;     // an isolated bus
  bus::Channels channels;
  std::string sim_log;     // the sim's stdout/stderr
  double timeout_s = 120;  // wall-clock limit
};

struct ResimResult {
  bool reproduced = false;
  int64_t states_compared = 0;
  int64_t boundaries_answered = 0;
  int64_t last_physics_step = -1;
  std::string message;  // the first mismatch, or why resim could not run
};

ResimResult Resim(const DecodedLog& log, const ResimOptions& options);

}  // namespace hbmpc::logger
