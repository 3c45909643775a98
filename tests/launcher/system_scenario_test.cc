// Issue 6's system scenarios: `hbmpc run` with every process real, each checked from what the run
// leaves behind (summary.json, run.lcmlog) and, where it can, by a measurement of its own:
//   - a short iLQG Stand in lockstep that scores above a bound and reruns bit for bit;
//   - a Push (extended protocol, predictive sampling) that reaches a re-spawned target;
//   - a realtime run whose reported real-time factor agrees with the logger's clock;
//   - two runs at the same time that neither see nor disturb each other.
// Timings in the comments were measured on the shared 2-core machine with other builds running.

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <system_error>
#include <vector>

#include "logger/decoded_log.h"
#include "model/model.h"
#include "tests/support/hbmpc_run.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

namespace fs = std::filesystem;
using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::robot_state_t;
using testing::RunToEnd;
using testing::Slurp;
using testing::StartRun;

const fs::path& Root() {
  static const fs::path root = testing::ScratchRoot("system_test");
  return root;
}

nlohmann::json Summary(const fs::path& dir) {
  return nlohmann::json::parse(Slurp(dir / "out/summary.json"));
}

logger::DecodedLog Log(const fs::path& dir) {
  return logger::LoadLog((dir / "out/run.lcmlog").string(), bus::Channels{});
}

// No process started for `dir` still runs (they all carry the output folder in their flags).
bool NothingLeftBehind(const fs::path& dir) {
  for (const auto& entry : fs::directory_iterator("/proc")) {
    if (entry.path().filename() == std::to_string(getpid())) continue;
    if (Slurp(entry.path() / "cmdline").find(dir.string()) != std::string::npos) return false;
  }
  return true;
}

// A passing test's folder goes; a failing one's stays for its logs.
void RemoveUnlessFailed(const fs::path& dir) {
  if (::testing::Test::HasFailure()) return;
  fs::remove_all(dir);
  std::error_code not_empty;
  fs::remove(Root(), not_empty);  // only once every test's folder has gone
}

// Every stream of the log numbered without a hole, nothing lost on disk, nothing undecodable.
void ExpectNoGaps(const logger::DecodedLog& log, const std::string& what) {
  EXPECT_TRUE(log.file.opened) << what << ": " << log.file.error;
  EXPECT_EQ(log.file.truncated_tail_bytes + log.file.skipped_bytes + log.file.bad_headers, 0)
      << what;
  EXPECT_EQ(log.eventnum_gaps, 0) << what;
  EXPECT_EQ(log.undecodable_count(), 0) << what;
  EXPECT_EQ(log.sequences.total_gaps(), 0) << what << ": " << log.sequences.ToJson().dump();
  for (const auto& [stream, count] : log.sequences.streams()) {
    EXPECT_EQ(count.out_of_order, 0) << what << ": " << stream;
    EXPECT_EQ(count.missed_at_start, 0) << what << ": " << stream;
  }
}

// The running episode's states as the logger received them: the first and the last (states while
// the sim is reset or stopped are idle).
struct Span {
  double first_sim = NAN, last_sim = NAN;
  int64_t first_us = 0, last_us = 0;  // the logger's receive times (us since the epoch)
};
Span RunningSpan(const logger::DecodedLog& log) {
  Span span;
  for (const auto& e : log.events) {
    const auto* s = std::get_if<robot_state_t>(&e.message);
    if (s == nullptr || s->control_source == robot_state_t::CONTROL_IDLE) continue;
    if (std::isnan(span.first_sim)) {
      span.first_sim = s->time;
      span.first_us = e.timestamp;
    }
    span.last_sim = s->time;
    span.last_us = e.timestamp;
  }
  return span;
}

// The Push scene's one marker (mocap body): the target as the sim shows it.
std::array<double, 3> Marker(const robot_state_t& s) {
  if (s.nmocap != 1) ADD_FAILURE() << "a Push state with " << s.nmocap << " markers";
  return {s.mocap_pos.at(0).at(0), s.mocap_pos.at(0).at(1), s.mocap_pos.at(0).at(2)};
}

// Stand with iLQG (default settings, every hardware thread) in lockstep, 2 s = 100 protocol
// steps. Stand's reward is at most 1 per step. Measured: score 96.3 (no step below 0.93), 22-50 s
// of wall time per run on 2 busy cores; the scripted planner on the same scenario falls at 1.44 s
// with 44.9. The bound, 90, is a mean above 0.9 per step over the whole 2 s.
TEST(SystemScenario, IlqgStandInLockstepScoresAboveTheBoundAndRerunsBitForBit) {
  const std::string yaml =
      "task: stand\nplanner: ilqg\ncost: shaped\nclock: lockstep\nepisode_seconds: 2\nseed: 0\n";
  std::vector<nlohmann::json> runs;
  for (const char* name : {"stand_a", "stand_b"}) {
    const fs::path dir = Root() / name;
    ASSERT_EQ(RunToEnd(dir, yaml), 0) << Slurp(dir / "hbmpc.log");
    EXPECT_TRUE(NothingLeftBehind(dir)) << name;
    runs.push_back(Summary(dir));
  }
  const nlohmann::json& a = runs[0];
  std::printf("iLQG Stand: score %.3f, %.1f s of wall time\n", a["score"].get<double>(),
              a["wall_seconds"].get<double>());
  EXPECT_EQ(a["planner"], "ilqg");
  EXPECT_EQ(a["env_steps"], 100);
  EXPECT_EQ(a["terminated_by"], "time_limit");
  EXPECT_EQ(a["fell"], false);
  EXPECT_EQ(a["reward_steps_missed"], 0);
  EXPECT_GT(a["score"].get<double>(), 90.0) << a["rewards"].dump();
  // Same scenario, same seed, lockstep: the same episode to the last bit of every reward.
  ASSERT_EQ(runs[1]["rewards"].size(), 100u);
  EXPECT_EQ(runs[1]["rewards"], a["rewards"]);
  EXPECT_EQ(runs[1]["score"].dump(), a["score"].dump());
  for (const char* name : {"stand_a", "stand_b"}) RemoveUnlessFailed(Root() / name);
}

// A Push on the extended protocol (a new target wherever the box reaches one) with predictive
// sampling, 5 iterations per plan, the hb cost, seed 0, lockstep. The sampling planner is
// deterministic in lockstep, so what was measured is what every run does: targets reached at
// protocol steps 29 (0.58 s) and 51 (1.02 s) of sim time, a fall only at 1.72 s. (Also measured:
// hb seed 1 reaches targets at steps 36, 68, 87 and seed 2 at 40, 52, 93; the shaped cost with
// seed 0 reaches none in 3 s.) 1.4 s leaves 19 steps of margin after the second target and ends
// before the fall; ~45-60 s of wall time on 2 busy cores.
TEST(SystemScenario, PushReachesARespawnedTargetAndTheSimMovesTheMarkerToIt) {
  const fs::path dir = Root() / "push";
  ASSERT_EQ(RunToEnd(dir,
                     "task: push\nprotocol: extended\nepisode_seconds: 1.4\n"
                     "planner: sampling\ncost: hb\nclock: lockstep\nplan_every: 10\n"
                     "iterations: 5\nseed: 0\n"),
            0)
      << Slurp(dir / "hbmpc.log");
  EXPECT_TRUE(NothingLeftBehind(dir));
  const nlohmann::json summary = Summary(dir);
  EXPECT_EQ(summary["planner"], "sampling");
  EXPECT_EQ(summary["terminated_by"], "time_limit");  // success does not end this protocol
  EXPECT_EQ(summary["env_steps"], 70);
  EXPECT_EQ(summary["success"], true);
  ASSERT_GE(summary["targets_reached"].get<int>(), 2) << summary.dump();
  const int cadence = summary["physics_steps_per_reward"].get<int>();

  const logger::DecodedLog log = Log(dir);
  ExpectNoGaps(log, "push");
  std::vector<std::array<double, 3>> respawned;    // SET_TARGET targets, in order
  std::map<int64_t, const robot_state_t*> states;  // physics step → state (the last re-send)
  std::map<int, int64_t> reached_at;  // n → the protocol step at which target n was reached
  for (const auto& e : log.events) {
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->command == episode_command_t::SET_TARGET) {
        respawned.push_back({c->target[0], c->target[1], c->target[2]});
      }
    }
    if (const auto* s = std::get_if<robot_state_t>(&e.message)) states[s->physics_step] = s;
    if (const auto* s = std::get_if<hbmpc_msgs::episode_status_t>(&e.message)) {
      reached_at.emplace(s->targets_reached, s->env_step);  // the first status with that count
    }
  }
  ASSERT_EQ(static_cast<int>(respawned.size()), summary["targets_reached"].get<int>());
  ASSERT_TRUE(reached_at.count(1) && reached_at.count(2));
  const int64_t first = reached_at[1] * cadence, second = reached_at[2] * cadence;
  ASSERT_TRUE(states.count(first) && states.count(second));
  EXPECT_NE(Marker(*states[first]), respawned[0])
      << "the re-spawned target is where the first one was";

  // The sim moved its marker before its next step: every state after the first success, up to
  // the second, shows the re-spawned target, bit for bit.
  int moved = 0;
  for (const auto& [step, s] : states) {
    if (step <= first || step > second) continue;
    EXPECT_EQ(Marker(*s), respawned[0]) << "physics step " << step;
    ++moved;
  }
  EXPECT_EQ(moved, (second - first) / cadence);

  // The second success is the box at the re-spawned target, measured from the state's own box
  // sensor (not the task manager's verdict): within HumanoidBench's 0.05 m.
  const model::ModelPtr push = model::LoadModel(model::ResolveScene("push"));
  const int box = push->sensor_adr[model::RequireId(push.get(), mjOBJ_SENSOR, "box_pos")];
  const double* at = &states[second]->sensordata[box];
  const double distance =
      std::hypot(at[0] - respawned[0][0], at[1] - respawned[0][1], at[2] - respawned[0][2]);
  std::printf("targets reached at protocol steps %lld and %lld; box %.4f m from the second\n",
              static_cast<long long>(reached_at[1]), static_cast<long long>(reached_at[2]),
              distance);
  EXPECT_LT(distance, 0.05);
  const double* before = &states[first]->sensordata[box];
  EXPECT_GT(std::hypot(before[0] - respawned[0][0], before[1] - respawned[0][1],
                       before[2] - respawned[0][2]),
            0.05)
      << "the re-spawned target was reached at once, which proves nothing";
  RemoveUnlessFailed(dir);
}

// A realtime run with the scripted planner, 3 s. The scripted planner (an open-loop posture) falls
// after 1.4-1.8 s in every Stand and Walk seed 0-5 (measured, lockstep), and a fall ends those
// tasks; a Push episode goes on after a fall, so it keeps the realtime clock running for all 3 s.
// realtime_rate is left at its default of 1.
// The test measures the factor itself from the logger's receive times of the states (the logger's
// clock, not the task manager's).
TEST(SystemScenario, ARealtimeRunReportsTheRealtimeFactorItKeeps) {
  const fs::path dir = Root() / "realtime";
  const auto started = std::chrono::steady_clock::now();
  ASSERT_EQ(RunToEnd(dir,
                     "task: push\nplanner: scripted\nclock: realtime\nepisode_seconds: 3\n"
                     "seed: 0\n"),
            0)
      << Slurp(dir / "hbmpc.log");
  const double outside_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  EXPECT_TRUE(NothingLeftBehind(dir));
  const nlohmann::json summary = Summary(dir);
  EXPECT_EQ(summary["clock"], "realtime");
  EXPECT_EQ(summary["terminated_by"], "time_limit");
  EXPECT_EQ(summary["env_steps"], 150);
  const double reported = summary["realtime_factor"].get<double>();
  const double sim_seconds = summary["sim_seconds"].get<double>();
  EXPECT_NEAR(sim_seconds, 3.0, 0.05);

  // Sim time against the logger's clock over the running episode's states.
  const Span span = RunningSpan(Log(dir));
  ASSERT_FALSE(std::isnan(span.first_sim));
  const double sim_elapsed = span.last_sim - span.first_sim;
  const double measured = sim_elapsed / (1e-6 * static_cast<double>(span.last_us - span.first_us));
  std::printf(
      "realtime factor: reported %.4f, measured from the log %.4f over %.2f s of sim time; "
      "the whole run took %.2f s\n",
      reported, measured, sim_elapsed, outside_wall);
  EXPECT_NEAR(reported / measured, 1.0, 0.10)
      << "reported " << reported << ", measured " << measured;
  EXPECT_NEAR(reported, 1.0, 0.10) << "sim_server's --realtime-rate is 1";
  // And from outside the whole system: the run cannot have been faster than its sim time.
  EXPECT_GT(outside_wall, 0.9 * sim_seconds);
  RemoveUnlessFailed(dir);
}

// The same for a realtime Walk with the real iLQG planner, at the slowed clock a 2-core machine can
// plan for (realtime_rate 0.25: 20 ms of sim per 80 ms of wall time). The factor is the subject,
// not the gait: a fall (which ends Walk) only shortens the span measured.
TEST(SystemScenario, ARealtimeWalkWithIlqgKeepsTheSlowedClockItReports) {
  const fs::path dir = Root() / "realtime_walk";
  ASSERT_EQ(RunToEnd(dir,
                     "task: walk\nplanner: ilqg\nclock: realtime\nrealtime_rate: 0.25\n"
                     "episode_seconds: 2\nseed: 0\n"),
            0)
      << Slurp(dir / "hbmpc.log");
  EXPECT_TRUE(NothingLeftBehind(dir));
  const nlohmann::json summary = Summary(dir);
  const std::string ended = summary["terminated_by"];
  EXPECT_TRUE(ended == "time_limit" || ended == "fell") << ended;
  const double reported = summary["realtime_factor"].get<double>();
  const Span span = RunningSpan(Log(dir));
  ASSERT_FALSE(std::isnan(span.first_sim));
  const double sim_elapsed = span.last_sim - span.first_sim;
  ASSERT_GT(sim_elapsed, 0.5);
  const double measured = sim_elapsed / (1e-6 * static_cast<double>(span.last_us - span.first_us));
  std::printf("realtime Walk (iLQG, rate 0.25): reported %.4f, measured %.4f over %.2f s, %s\n",
              reported, measured, sim_elapsed, ended.c_str());
  EXPECT_NEAR(reported / measured, 1.0, 0.10);
  EXPECT_NEAR(reported, 0.25, 0.025);
  EXPECT_GT(summary["planner_iterations"].get<int64_t>(), 10);

  // Realtime publishes a state at every physics step, and the planner plans from it rolled
  // forward by the delay it measured: at rate 0.25 a ~30 ms iteration is ~7.5 ms of sim time.
  const logger::DecodedLog log = Log(dir);
  int64_t previous_step = -1, state_pairs = 0, consecutive = 0;
  std::vector<double> predictions;
  for (const auto& e : log.events) {
    if (const auto* st = std::get_if<robot_state_t>(&e.message)) {
      if (st->episode_id < 1) continue;
      if (previous_step >= 0) {
        ++state_pairs;
        if (st->physics_step == previous_step + 1) ++consecutive;
      }
      previous_step = st->physics_step;
    } else if (const auto* ps = std::get_if<hbmpc_msgs::planner_status_t>(&e.message)) {
      predictions.push_back(ps->state_prediction_ms);
    }
  }
  ASSERT_GT(state_pairs, 500);
  EXPECT_GT(static_cast<double>(consecutive) / static_cast<double>(state_pairs), 0.99);
  ASSERT_GT(predictions.size(), 10u);
  std::sort(predictions.begin(), predictions.end());
  const double median_prediction = predictions[predictions.size() / 2];
  std::printf("latency compensation: median %.1f ms of sim time, max %.1f\n", median_prediction,
              predictions.back());
  EXPECT_GE(median_prediction, 2.0);  // at least one physics step
  EXPECT_LE(predictions.back(), 100.0);
  // The sim's own account of the plans it applied.
  std::ifstream sim_file(dir / "out/sim_summary.json");
  const nlohmann::json sim = nlohmann::json::parse(sim_file);
  EXPECT_GT(sim["plans_applied"].get<int64_t>(), 10);
  const double stale = sim["stale_plan_fraction"].get<double>();
  EXPECT_GE(stale, 0.0);
  EXPECT_LE(stale, 1.0);
  EXPECT_GT(sim["plan_latency_ms_p95"].get<double>(), 0.0);
  EXPECT_GE(sim["plan_latency_ms_p95"].get<double>(), sim["plan_latency_ms_median"].get<double>());
  // Plans answer states from before the step that uses them: no negative ages.
  EXPECT_GE(sim["plan_age_ms_mean"].get<double>(), 0.0);
  RemoveUnlessFailed(dir);
}

// Two scripted Push episodes in lockstep, seeds 1 and 2 on the same scene: were their buses one,
// each task manager would score the other's states too (same model, same episode id). First each
// alone, then both at once. Push, because a fall does not end it (the scripted planner falls after
// 1.4-1.8 s), so that 30 s of sim time keep both running for seconds (measured: 0.55 s of wall
// time per 10 s alone, 2.8 and 3.3 s for 30 s side by side). Two runs started together began their
// episodes up to 0.6 s apart in the measurements; the test checks that the episodes overlapped.
TEST(SystemScenario, TwoRunsAtTheSameTimeDoNotInterfere) {
  const std::map<std::string, std::string> yaml = {
      {"one", "task: push\nplanner: scripted\nclock: lockstep\nepisode_seconds: 30\nseed: 1\n"},
      {"two", "task: push\nplanner: scripted\nclock: lockstep\nepisode_seconds: 30\nseed: 2\n"}};
  std::map<std::string, nlohmann::json> alone;
  for (const auto& [name, text] : yaml) {
    const fs::path dir = Root() / ("alone_" + name);
    ASSERT_EQ(RunToEnd(dir, text), 0) << Slurp(dir / "hbmpc.log");
    alone[name] = Summary(dir);
  }
  ASSERT_NE(alone["one"]["rewards"], alone["two"]["rewards"]) << "the seeds must tell runs apart";

  const fs::path together = Root() / "together";
  std::map<std::string, std::unique_ptr<testing::Process>> runs;
  for (const auto& [name, text] : yaml) runs[name] = StartRun(together / name, text);
  std::map<std::string, std::set<int32_t>> sim_pids;
  std::map<std::string, Span> spans;
  for (const auto& [name, run] : runs) {
    const fs::path dir = together / name;
    ASSERT_EQ(run->Wait(300).value_or(-1), 0) << Slurp(dir / "hbmpc.log");
    const nlohmann::json summary = Summary(dir);
    for (const char* key : {"env_steps", "terminated_by", "fall_time", "rewards", "score"}) {
      EXPECT_EQ(summary[key].dump(), alone[name][key].dump()) << name << ": " << key;
    }
    EXPECT_EQ(summary["state_gaps"], 0) << name;
    EXPECT_EQ(summary["reward_steps_missed"], 0) << name;
    const logger::DecodedLog log = Log(dir);
    ExpectNoGaps(log, name);
    spans[name] = RunningSpan(log);
    // Each logger heard one process of each kind: its own run's.
    std::map<std::string, std::set<int32_t>> pids;
    for (const auto& e : log.events) {
      if (const auto* h = std::get_if<hbmpc_msgs::heartbeat_t>(&e.message)) {
        pids[h->process].insert(h->pid);
      }
    }
    for (const char* process : {"sim_server", "scripted_planner", "task_manager", "logger"}) {
      EXPECT_EQ(pids[process].size(), 1u) << name << ": heartbeats of " << process;
    }
    sim_pids[name] = pids["sim_server"];
  }
  EXPECT_NE(sim_pids["one"], sim_pids["two"]);
  // Side by side indeed: the two episodes' wall-clock spans (one host, one clock) overlap.
  const int64_t overlap_us = std::min(spans["one"].last_us, spans["two"].last_us) -
                             std::max(spans["one"].first_us, spans["two"].first_us);
  std::printf("episodes: %.3f s and %.3f s of wall time, %.3f s of them together\n",
              1e-6 * static_cast<double>(spans["one"].last_us - spans["one"].first_us),
              1e-6 * static_cast<double>(spans["two"].last_us - spans["two"].first_us),
              1e-6 * static_cast<double>(overlap_us));
  EXPECT_GT(overlap_us, 0) << "the runs did not run at the same time";
  EXPECT_TRUE(NothingLeftBehind(together));
  for (const char* name : {"alone_one", "alone_two", "together"}) RemoveUnlessFailed(Root() / name);
}

}  // namespace
}  // namespace hbmpc
