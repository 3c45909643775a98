// Scenario 9 of issue 8: the simulation diverges mid-episode. Detected by the sim, reported on the
// bus, the episode ends with that reason, nothing crashes and `hbmpc run` exits 0 (an episode that
// ran is a result, README.md).
//
// The provocation is physics, not a message (a plan with NaN is rejected before it is applied): the
// test writes a copy of the Stand scene whose only change is the timestep, 0.1 s instead of 0.002
// s. Euler integration of the H1's stiff position actuators and contacts is unstable at that step,
// and MuJoCo raises its bad-acceleration warning within about ten physics steps, which
// sim_server::Simulation::CheckDivergence turns into a diverged state. The control case runs the
// same generated scene with the original timestep and must not diverge, so it is the timestep that
// does it. (That the planners discard diverging rollouts is unit-tested in
// tests/mpc_server/sampling/sampling_planner_test.cc, where every rollout starts above mjMAXVAL.)

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "bus/channels.h"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "logger/decoded_log.h"
#include "logger/report.h"
#include "model/model.h"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_status_t;
using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::Process;

// The Stand scene with another timestep, written into dir (its include made relative to dir, since
// MuJoCo 2.2.2 resolves includes against the scene's folder).
std::string StandSceneWithTimestep(const std::string& dir, const std::string& timestep) {
  namespace fs = std::filesystem;
  std::string xml = Slurp(model::ResolveScene("stand"));
  const auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = xml.find(from);
    if (at == std::string::npos) throw std::runtime_error("stand.xml has no '" + from + "'");
    xml.replace(at, from.size(), to);
  };
  // Built with append, not operator+: GCC 12 misreports "x" + std::string as -Wrestrict.
  std::string include = "\"";
  include.append(fs::relative(fs::path(model::AssetsDir()) / "h1/h1.xml", dir).string());
  include.append("\"");
  replace("\"../h1/h1.xml\"", include);
  replace("timestep=\"0.002\"", "timestep=\"" + timestep + "\"");
  const std::string path = dir + "/stand_dt_" + timestep + ".xml";
  std::ofstream(path) << xml;
  return path;
}

struct RunResult {
  std::optional<int> exit_status;
  std::string output;
  nlohmann::json summary;
};

// One lockstep Stand episode with the scripted planner under `hbmpc run`.
RunResult RunStand(const std::string& dir, const std::string& scene, double seconds) {
  std::ofstream(dir + "/stand.yaml")
      << "task: stand\nscene: " << scene
      << "\nplanner: scripted\nclock: lockstep\nepisode_seconds: " << seconds
      << "\ntimeout_seconds: 60\n";
  Process hbmpc({BinPath("hbmpc"), "run", dir + "/stand.yaml", "--out", dir + "/out", "--quiet"},
                dir + "/hbmpc.log");
  RunResult r;
  r.exit_status = hbmpc.Wait(90.0);
  if (!r.exit_status) hbmpc.Stop();
  r.output = Slurp(dir + "/hbmpc.log");
  std::ifstream summary(dir + "/out/summary.json");
  if (summary) r.summary = nlohmann::json::parse(summary);
  return r;
}

TEST(Divergence, ControlTheGeneratedSceneAtItsOwnTimestepRunsWithoutDiverging) {
  const std::string dir = FreshDir("divergence_control");
  const RunResult r = RunStand(dir, StandSceneWithTimestep(dir, "0.002"), 1.0);
  ASSERT_EQ(r.exit_status, std::optional<int>(0)) << r.output;
  EXPECT_NE(r.summary["terminated_by"], "diverged") << r.summary.dump();
  EXPECT_EQ(Slurp(dir + "/out/logs/sim_server.log").find("simulation diverged"), std::string::npos);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

TEST(Divergence, AnUnstableTimestepEndsTheEpisodeDivergedAndHbmpcRunReportsIt) {
  const std::string dir = FreshDir("divergence");
  const RunResult r = RunStand(dir, StandSceneWithTimestep(dir, "0.1"), 5.0);
  ASSERT_EQ(r.exit_status, std::optional<int>(0)) << r.output;
  EXPECT_NE(r.output.find("diverged"), std::string::npos) << r.output;  // the result line
  ASSERT_FALSE(r.summary.is_null()) << r.output;
  EXPECT_EQ(r.summary["terminated_by"], "diverged") << r.summary.dump();
  EXPECT_FALSE(r.summary["fell"].get<bool>()) << r.summary.dump();
  const std::string sim_log = Slurp(dir + "/out/logs/sim_server.log");
  EXPECT_NE(sim_log.find("simulation diverged: MuJoCo warning"), std::string::npos) << sim_log;

  // The recording: a diverged state, the sim's FAILED heartbeat, and the task manager's last
  // status ENDED_DIVERGED.
  const logger::DecodedLog log = logger::LoadLog(dir + "/out/run.lcmlog", bus::Channels{});
  int diverged_states = 0, failed_sim_beats = 0;
  double diverged_at = -1;
  int64_t diverged_step = -1;
  const episode_status_t* last_status = nullptr;
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<robot_state_t>(&e.message)) {
      if (s->episode_id == 1 && s->diverged) {
        if (diverged_states++ == 0) {
          diverged_at = s->time;
          diverged_step = s->physics_step;
        }
      }
    } else if (const auto* h = std::get_if<heartbeat_t>(&e.message)) {
      failed_sim_beats += h->process == "sim_server" && h->state == heartbeat_t::FAILED;
    } else if (const auto* st = std::get_if<episode_status_t>(&e.message)) {
      if (st->episode_id == 1) last_status = st;
    }
  }
  EXPECT_GE(diverged_states, 1);
  EXPECT_GE(failed_sim_beats, 1);
  ASSERT_NE(last_status, nullptr);
  EXPECT_EQ(last_status->phase,
            +episode_status_t::PHASE_ENDED);  // + : lcm constants have no definition
  EXPECT_EQ(last_status->ended_by, +episode_status_t::ENDED_DIVERGED) << last_status->reason;

  // The log alone tells the same story.
  const nlohmann::json report = logger::ReportFromLog(log);
  EXPECT_EQ(report["terminated_by"], "diverged");
  EXPECT_EQ(report["score"], r.summary["score"]);

  // MuJoCo resets mjData itself on a bad acceleration, so the diverged state's time and pose are
  // those of the reset, not of the blow-up; physics_step still counts the steps taken.
  std::cout << "first diverged state: physics step " << diverged_step << ", time " << diverged_at
            << " s; " << r.summary["env_steps"] << " protocol steps scored, score "
            << r.summary["score"] << "; reason: " << r.summary["reason"] << "\n";
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// A bounded sim_server run (--max-sim-seconds, as benchmarks and scripts use it) that diverges
// cannot reach its end: it stops there and exits 1 instead of waiting for a RESET forever.
TEST(Divergence, ABoundedSimRunEndsAtTheDivergenceWithExitOne) {
  const std::string dir = FreshDir("divergence_bounded");
  Process sim({BinPath("sim_server"), "--lcm-url", testing::TestBusUrl(7893), "--scene",
               StandSceneWithTimestep(dir, "0.1"), "--clock", "free", "--autostart",
               "--max-sim-seconds", "3"},
              dir + "/sim.log");
  const std::optional<int> status = sim.Wait(30.0);
  if (!status) sim.Stop();
  EXPECT_EQ(status, std::optional<int>(1)) << Slurp(dir + "/sim.log");
  EXPECT_NE(Slurp(dir + "/sim.log").find("diverged"), std::string::npos) << Slurp(dir + "/sim.log");
}

}  // namespace
}  // namespace hbmpc
