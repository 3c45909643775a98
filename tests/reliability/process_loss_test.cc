// Scenarios 1 and 5 of issue 8: the planner killed and restarted mid-Stand, and sim_server killed
// mid-episode, with real processes on a private bus.
//
// Realtime runs here are slowed (--realtime-rate): on the shared 2-core CI machine one iLQG
// iteration takes ~0.2 s of wall time, too slow for Stand at full speed even without an outage.
// Outages are measured in sim time, which is what the robot experiences.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/types.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::planner_status_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::Counter;
using testing::HandleUntil;
using testing::Process;

// The task manager aborts an episode after 3 silent sim periods, and on the loaded 2-core machine
// the sim has been starved for 0.3 s. A fallback still shows at once: a heartbeat goes out
// whenever the sim's state changes.
constexpr double kSimHeartbeatS = 0.5;
constexpr double kShortSimHeartbeatS = 0.1;  // where noticing a lost sim quickly is the point

// Slowed runs: a quarter of real time, so that iLQG with the full line search keeps up on the
// shared 2-core machine, states every 10 physics steps, and a 0.2 s horizon (iLQG Stand holds
// with it: 965.7 per 1000 steps over 4 s) so that the last plan surely runs out inside a 0.3 s
// outage: the tests are about the fallback, and with the default 0.35 s the outcome would depend
// on timing.
constexpr double kSlowedRate = 0.25;
const std::vector<std::string> kSlowedPlannerSettings = {"horizon=0.2"};
// Full speed: the planner settings of scenarios/stand_realtime.yaml (an iteration of ~9 ms),
// states at every physics step.
const std::vector<std::string> kRealtimePlannerSettings = {
    "horizon=0.2", "derivative_skip=7", "num_step_sizes=4", "max_step_size=0.4642",
    "min_step_size=0.0464"};

// The flags that name the episode's task and cost, as the launcher gives them.
const std::vector<std::string> kStandFlags = {"--task", "stand", "--cost", "shaped"};

double Goal(const planner_status_t& s, const std::string& name) {
  for (int i = 0; i < s.num_goals; ++i) {
    if (s.goal_names[i] == name) return s.goal_values[i];
  }
  return NAN;
}

// sim_server (realtime), a planner and task_manager for one Stand episode, started by hand as the
// launcher would, and a test bus watching them.
class StandSystem {
 public:
  struct Options {
    double rate = kSlowedRate;  // the sim's --realtime-rate
    double episode_seconds = 4.0;
    std::string planner = "mpc_server";      // or "scripted_planner"
    std::vector<std::string> manager_flags;  // more task_manager flags (cost parameters)
    double sim_heartbeat_s = kSimHeartbeatS;
    int publish_every = 10;  // physics steps per published state
    std::vector<std::string> planner_settings = kSlowedPlannerSettings;  // iLQG --setting
  };

  StandSystem(int port, const std::string& dir, const Options& options)
      : url_(testing::TestBusUrl(port)),
        dir_(dir),
        planner_name_(options.planner),
        planner_settings_(options.planner_settings),
        bus_(url_) {
    const double rate = options.rate, episode_seconds = options.episode_seconds;
    const std::vector<std::string>& manager_flags = options.manager_flags;
    bus_.Subscribe<robot_state_t>(
        "HBMPC_STATE", "state",
        [this](const robot_state_t& s) {
          if (s.episode_id == 1) sim_time_ = s.time;
        },
        10000);
    bus_.Subscribe<heartbeat_t>(
        "HBMPC_HEARTBEAT", "heartbeat",
        [this](const heartbeat_t& h) {
          heartbeats_[h.process] = h;
          if (h.process == "sim_server" && h.state == heartbeat_t::DEGRADED) ++sim_degraded_beats_;
        },
        1000);
    bus_.Subscribe<planner_status_t>(
        "HBMPC_PLANNER_STATUS", "planner_status",
        [this](const planner_status_t& s) { planner_statuses_.push_back(s); }, 1000);
    sim_ = std::make_unique<Process>(
        std::vector<std::string>{BinPath("sim_server"), "--lcm-url", url_, "--clock", "realtime",
                                 "--realtime-rate", std::to_string(rate), "--publish-every",
                                 std::to_string(options.publish_every), "--heartbeat-period",
                                 std::to_string(options.sim_heartbeat_s)},
        dir + "/sim_server.log");
    StartPlanner();
    std::vector<std::string> manager_argv = {BinPath("task_manager"),
                                             "--lcm-url",
                                             url_,
                                             "--task",
                                             "stand",
                                             "--episode-seconds",
                                             std::to_string(episode_seconds),
                                             "--clock",
                                             "realtime",
                                             "--wait-for",
                                             "sim_server," + planner_name_,
                                             "--summary-json",
                                             dir + "/summary.json"};
    manager_argv.insert(manager_argv.end(), manager_flags.begin(), manager_flags.end());
    manager_ = std::make_unique<Process>(manager_argv, dir + "/task_manager.log");
  }

  // A supervisor restarts the planner as it was, and the episode comes from the bus; so a planner
  // (re)started with other or no task and cost flags (episode_flags) must take them from there.
  void StartPlanner(const std::vector<std::string>& episode_flags = kStandFlags) {
    ++planner_starts_;
    planner_statuses_.clear();
    const std::string log = planner_log();
    if (planner_name_ == "scripted_planner") {
      planner_ = std::make_unique<Process>(
          std::vector<std::string>{BinPath("scripted_planner"), "--lcm-url", url_}, log);
    } else {
      std::vector<std::string> argv = {
          BinPath("mpc_server"), "--lcm-url", url_, "--planner", "ilqg", "--mode", "realtime",
          "--threads",           "2"};
      for (const std::string& setting : planner_settings_) {
        argv.insert(argv.end(), {"--setting", setting});
      }
      argv.insert(argv.end(), episode_flags.begin(), episode_flags.end());
      planner_ = std::make_unique<Process>(argv, log);
    }
  }

  // Fallback heartbeats from here on count; those of the start-up (no plan yet) do not.
  void KillPlanner() {
    sim_degraded_beats_ = 0;
    planner_->Signal(SIGKILL);
    planner_->Wait(5.0);
    heartbeats_.erase(planner_name_);
  }

  bool WaitForSimTime(double t, double timeout_s) {
    return HandleUntil(
        bus_, [&] { return sim_time_ >= t - 1e-9; }, timeout_s);
  }
  // Like WaitForSimTime, but also done when the episode has ended (the task manager exits then, and
  // the sim stops stepping).
  void WaitForSimTimeOrTheEnd(double t, double timeout_s) {
    HandleUntil(
        bus_, [&] { return sim_time_ >= t - 1e-9 || !manager_->Running(); }, timeout_s);
  }
  // Handles messages for a while (statuses and heartbeats keep arriving).
  void HandleFor(double seconds) {
    HandleUntil(
        bus_, [] { return false; }, seconds);
  }
  // Handles messages until the task manager exits; returns its exit status.
  std::optional<int> WaitForManager(double timeout_s) {
    HandleUntil(
        bus_, [&] { return !manager_->Running(); }, timeout_s);
    return manager_->Wait(0.0);
  }
  // Waits for a heartbeat of process published after now; returns it.
  std::optional<heartbeat_t> FreshHeartbeat(const std::string& process, double timeout_s) {
    const int64_t after = bus::WallMicros();
    const bool ok = HandleUntil(
        bus_, [&] { return heartbeats_.count(process) && heartbeats_[process].utime > after; },
        timeout_s);
    return ok ? std::optional(heartbeats_[process]) : std::nullopt;
  }

  nlohmann::json Summary() const {
    std::ifstream in(dir_ + "/summary.json");
    return nlohmann::json::parse(in);
  }

  double sim_time() const { return sim_time_; }
  int sim_degraded_beats() const { return sim_degraded_beats_; }
  std::string planner_log() const {
    return dir_ + "/" + planner_name_ + "_" + std::to_string(planner_starts_) + ".log";
  }
  // The planner statuses since the planner was last started (only it publishes them).
  const std::vector<planner_status_t>& planner_statuses() const { return planner_statuses_; }
  Process& sim() { return *sim_; }
  Process& planner() { return *planner_; }
  Process& manager() { return *manager_; }

 private:
  std::string url_, dir_, planner_name_;
  std::vector<std::string> planner_settings_;
  bus::Bus bus_;
  double sim_time_ = -1;
  int sim_degraded_beats_ = 0;
  int planner_starts_ = 0;
  std::map<std::string, heartbeat_t> heartbeats_;
  std::vector<planner_status_t> planner_statuses_;
  std::unique_ptr<Process> sim_, planner_, manager_;
};

// The planner SIGKILLed at t = 2 s of a 4 s Stand and started again once `restart_after` of sim
// time has passed. Returns the outage the robot saw: sim time from the state of the old planner's
// last plan to that of the new planner's first.
double ShortOutage(const std::string& name, int port, const StandSystem::Options& options,
                   double restart_after) {
  const std::string dir = FreshDir(name);
  constexpr double kKillAt = 2.0;
  StandSystem system(port, dir, options);
  EXPECT_TRUE(system.WaitForSimTime(kKillAt, 30.0)) << Slurp(dir + "/task_manager.log");
  const heartbeat_t before = *system.FreshHeartbeat("sim_server", 2.0);
  EXPECT_GT(Counter(before, "plan_accepted"), 5) << "no plans before the outage";
  system.KillPlanner();
  const double killed_at = system.sim_time();
  const double last_plan_from =
      system.planner_statuses().empty() ? NAN : system.planner_statuses().back().utime * 1e-6;
  if (restart_after > 0) {
    EXPECT_TRUE(system.WaitForSimTime(killed_at + restart_after, 10.0));
  }
  system.StartPlanner();
  const heartbeat_t at_restart = *system.FreshHeartbeat("sim_server", 2.0);

  EXPECT_EQ(system.WaitForManager(60.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  const nlohmann::json summary = system.Summary();
  EXPECT_EQ(summary["terminated_by"], "time_limit");
  EXPECT_EQ(summary["fell"], false);
  EXPECT_EQ(summary["env_steps"], 200);
  // The sim ran out the last plan, then held its fallback until the new planner's first plan, and
  // said so.
  EXPECT_GT(system.sim_degraded_beats(), 0);
  // The new planner joined the running episode from the state stream and its plans were used.
  const auto planner = system.FreshHeartbeat("mpc_server", 3.0);
  EXPECT_TRUE(planner);
  if (!planner) return NAN;
  EXPECT_EQ(planner->pid, system.planner().pid());
  EXPECT_EQ(Counter(*planner, "episode_joined"), 1);
  EXPECT_GT(Counter(*planner, "plans_published"), 5);
  const heartbeat_t after = *system.FreshHeartbeat("sim_server", 2.0);
  EXPECT_GT(Counter(after, "plan_accepted"), Counter(at_restart, "plan_accepted") + 5);
  EXPECT_GT(Counter(after, "fallback_steps"), Counter(before, "fallback_steps"));
  const double first_plan_from =
      system.planner_statuses().empty() ? NAN : system.planner_statuses().front().utime * 1e-6;
  const double outage = first_plan_from - last_plan_from;
  std::cout << name << ": killed at t = " << killed_at << " s, restarted " << restart_after
            << " s later; outage " << outage << " s (last plan from t = " << last_plan_from
            << ", first new from t = " << first_plan_from << "), fallback steps "
            << Counter(after, "fallback_steps") - Counter(before, "fallback_steps")
            << ", degraded heartbeats " << system.sim_degraded_beats() << ", score "
            << summary["score"] << "\n";
  EXPECT_TRUE(system.sim().Running());
  EXPECT_EQ(system.planner().Stop(), 0);
  EXPECT_EQ(system.sim().Stop(), 0);
  return outage;
}

// Slowed to a quarter of real time, restarted 0.3 s (sim time) after the kill.
TEST(PlannerLoss, AShortOutageMidStandIsRiddenOutOnTheFallbackAndPlansResume) {
  const double outage = ShortOutage("short_outage", 7901, StandSystem::Options{}, 0.3);
  EXPECT_GE(outage, 0.3);
}

// At full speed with the realtime Stand settings. Restarted at once, the new planner's first plan
// came 28-38 ms (sim time) after the old one's last (three runs): too short to reach the
// fallback. So it is restarted 0.3 s after the kill, as in the slowed run.
TEST(PlannerLoss, AShortOutageAtFullSpeedIsRiddenOutAndPlansResume) {
  StandSystem::Options options;
  options.rate = 1.0;
  options.publish_every = 1;
  options.planner_settings = kRealtimePlannerSettings;
  const double outage = ShortOutage("short_outage_full_speed", 7905, options, 0.3);
  EXPECT_GE(outage, 0.3);
}

// A planner restarted mid-episode by a supervisor that does not know the episode — without task and
// cost flags (the defaults), or with other ones — plans for the episode's task and cost with its
// cost parameters: the task manager re-announces the episode when the new planner's first heartbeat
// shows up. Restarted twice in one Stand episode, whose task manager sets goal.head_height.
TEST(PlannerLoss, APlannerRestartedWithOtherOrNoTaskFlagsTakesTheEpisodeFromTheBus) {
  const std::string dir = FreshDir("restart_flags");
  constexpr double kRate = 0.25, kHeadHeight = 1.6;  // the Stand cost's default is 1.65
  StandSystem::Options options;
  options.rate = kRate;
  options.manager_flags = {"--cost-param", "goal.head_height=" + std::to_string(kHeadHeight)};
  StandSystem system(7904, dir, options);
  const std::vector<std::vector<std::string>> restarts = {{}, {"--task", "walk", "--cost", "hb"}};
  double kill_at = 1.0;
  for (const std::vector<std::string>& flags : restarts) {
    SCOPED_TRACE(flags.empty() ? "no task or cost flags" : "--task walk --cost hb");
    ASSERT_TRUE(system.WaitForSimTime(kill_at, 60.0)) << Slurp(dir + "/task_manager.log");
    system.KillPlanner();
    system.StartPlanner(flags);
    // Its heartbeats until it has planned a while after the re-announcement.
    std::optional<heartbeat_t> beat;
    for (int i = 0; i < 40; ++i) {
      beat = system.FreshHeartbeat("mpc_server", 5.0);
      if (beat && Counter(*beat, "cost_parameters_set") > 0 &&
          Counter(*beat, "plans_published") > 5) {
        break;
      }
    }
    ASSERT_TRUE(beat) << "the restarted planner never reported";
    EXPECT_EQ(beat->pid, system.planner().pid());
    EXPECT_EQ(beat->detail, "ilqg on stand/shaped");
    EXPECT_EQ(Counter(*beat, "episode_joined"), 1);
    EXPECT_EQ(Counter(*beat, "command_accepted"), 1) << "one re-announcement, no RESET";
    EXPECT_EQ(Counter(*beat, "cost_parameters_set"), 1);
    EXPECT_GT(Counter(*beat, "plans_published"), 5);
    // Its statuses: the Stand cost (no walk goals) with the episode's head height, but for at most
    // the one or two planner loops before the re-announcement arrived.
    const std::vector<planner_status_t>& statuses = system.planner_statuses();
    ASSERT_FALSE(statuses.empty());
    int other = 0;
    for (const planner_status_t& status : statuses) {
      other += Goal(status, "goal.head_height") != kHeadHeight;
    }
    EXPECT_LE(other, 2) << "of " << statuses.size() << " statuses";
    EXPECT_EQ(Goal(statuses.back(), "goal.head_height"), kHeadHeight);
    EXPECT_TRUE(std::isnan(Goal(statuses.back(), "goal.speed")));
    if (!flags.empty()) {  // it did start with its own flags' cost, and left it
      const std::string log = Slurp(system.planner_log());
      const size_t own = log.find("planning walk with the hb cost");
      EXPECT_NE(own, std::string::npos) << log;
      EXPECT_NE(log.find("planning stand with the shaped cost", own), std::string::npos) << log;
    }
    std::cout << (flags.empty() ? "no flags" : "--task walk --cost hb")
              << ": restarted at t = " << kill_at << " s, " << other << " of " << statuses.size()
              << " statuses before the re-announcement\n";
    kill_at = system.sim_time() + 0.75;
  }
  ASSERT_EQ(system.WaitForManager(60.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  const nlohmann::json summary = system.Summary();
  std::cout << "two restarts: " << summary["terminated_by"] << ", score " << summary["score"]
            << " over " << summary["env_steps"] << " steps\n";
  EXPECT_EQ(system.planner().Stop(), 0);
  EXPECT_EQ(system.sim().Stop(), 0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

// Holding the last posture on the position servos, the H1 falls within about 2 s of sim time of
// losing its planner (NOTES.md); the outage lasts the rest of the episode, 5 s, so that the fall
// is certain and happens while no planner runs. The planner is started again only once the fall has
// ended the episode (or the outage is over, which would fail the test).
TEST(PlannerLoss, AnOutageLongEnoughToFallIsRecordedAndNothingCrashes) {
  const std::string dir = FreshDir("long_outage");
  constexpr double kRate = 1.0, kKillAt = 1.0, kOutage = 5.0, kEpisode = 6.0;
  StandSystem::Options options;  // full speed, as AShortOutageAtFullSpeed...
  options.rate = kRate;
  options.publish_every = 1;
  options.planner_settings = kRealtimePlannerSettings;
  options.episode_seconds = kEpisode;
  StandSystem system(7902, dir, options);
  ASSERT_TRUE(system.WaitForSimTime(kKillAt, 30.0)) << Slurp(dir + "/task_manager.log");
  system.KillPlanner();
  const double killed_at = system.sim_time();
  system.WaitForSimTimeOrTheEnd(killed_at + kOutage, kOutage / kRate + 10.0);
  const bool ended_in_the_outage = !system.manager().Running();
  system.StartPlanner();
  ASSERT_TRUE(system.FreshHeartbeat("mpc_server", 10.0)) << "the restarted planner never reported";

  ASSERT_EQ(system.WaitForManager(60.0), std::optional<int>(0)) << Slurp(dir + "/task_manager.log");
  const nlohmann::json summary = system.Summary();
  EXPECT_GT(system.sim_degraded_beats(), 0);
  EXPECT_TRUE(ended_in_the_outage) << "the episode outlived a " << kOutage << " s outage";
  EXPECT_EQ(summary["fell"], true) << summary.dump();
  EXPECT_EQ(summary["terminated_by"], "fell");
  const double fall_time = summary["fall_time"].get<double>();
  EXPECT_GE(fall_time, killed_at) << "fell before the planner was lost";
  EXPECT_LE(fall_time, killed_at + kOutage) << "fell after the planner came back";
  EXPECT_LT(summary["env_steps"].get<int>(), kEpisode * 50) << "the fall ended the episode early";
  std::cout << "long outage (" << kOutage << " s from t = " << killed_at << " s): fell "
            << summary["fell"] << ", fall_time " << summary["fall_time"] << ", terminated_by "
            << summary["terminated_by"] << ", score " << summary["score"] << "\n";
  EXPECT_TRUE(system.sim().Running());
  EXPECT_TRUE(system.planner().Running());
  EXPECT_EQ(system.planner().Stop(), 0);
  EXPECT_EQ(system.sim().Stop(), 0);
}

TEST(SimLoss, TheTaskManagerAbortsWithinThreeHeartbeatPeriods) {
  const std::string dir = FreshDir("sim_killed");
  StandSystem::Options options;
  options.rate = 1.0;
  options.episode_seconds = 30.0;
  options.planner = "scripted_planner";
  options.sim_heartbeat_s = kShortSimHeartbeatS;
  StandSystem system(7903, dir, options);
  ASSERT_TRUE(system.WaitForSimTime(1.0, 30.0)) << Slurp(dir + "/task_manager.log");
  system.sim().Signal(SIGKILL);
  const double killed = bus::MonotonicSeconds();
  const std::optional<int> status = system.WaitForManager(10.0);
  const double noticed = bus::MonotonicSeconds() - killed;
  ASSERT_EQ(status, std::optional<int>(1)) << Slurp(dir + "/task_manager.log");
  // Silent for 3 periods is the rule; one more period covers the phase of the last heartbeat
  // and the task manager's 50 ms loop.
  EXPECT_LE(noticed, 4 * kShortSimHeartbeatS + 0.2);
  const nlohmann::json summary = system.Summary();
  EXPECT_EQ(summary["terminated_by"], "aborted");
  EXPECT_NE(summary["reason"].get<std::string>().find("sim_server went silent"), std::string::npos)
      << summary["reason"];
  std::cout << "task_manager noticed the lost sim after " << noticed << " s\n";
  EXPECT_TRUE(system.planner().Running());
  EXPECT_EQ(system.planner().Stop(), 0);
}

// Children of pid whose executable is named name.
std::vector<pid_t> ChildrenNamed(pid_t parent, const std::string& name) {
  std::vector<pid_t> found;
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string status = Slurp(entry.path().string() + "/status");
    if (status.find("Name:\t" + name + "\n") == std::string::npos) continue;
    if (status.find("PPid:\t" + std::to_string(parent) + "\n") == std::string::npos) continue;
    found.push_back(static_cast<pid_t>(std::stoi(entry.path().filename().string())));
  }
  return found;
}

TEST(SimLoss, UnderHbmpcRunTheLauncherExitsOneNamingSimServerAndLeavesNothingBehind) {
  const std::string dir = FreshDir("sim_killed_run");
  std::ofstream(dir + "/stand.yaml") << "task: stand\nplanner: scripted\nclock: realtime\n"
                                        "episode_seconds: 30\ntimeout_seconds: 60\n";
  Process hbmpc({BinPath("hbmpc"), "run", dir + "/stand.yaml", "--out", dir + "/out", "--quiet"},
                dir + "/hbmpc.log");
  // Once the task manager logged the start, the sim is stepping.
  const double deadline = bus::MonotonicSeconds() + 30.0;
  while (Slurp(dir + "/out/logs/task_manager.log").find("started") == std::string::npos &&
         bus::MonotonicSeconds() < deadline && hbmpc.Running()) {
    usleep(50000);
  }
  const std::vector<pid_t> sims = ChildrenNamed(hbmpc.pid(), "sim_server");
  ASSERT_EQ(sims.size(), 1u) << Slurp(dir + "/hbmpc.log");
  std::vector<pid_t> children;
  for (const char* name : {"scripted_planne", "task_manager", "logger"}) {  // comm is 15 chars
    for (pid_t p : ChildrenNamed(hbmpc.pid(), name)) children.push_back(p);
  }
  kill(sims[0], SIGKILL);
  EXPECT_EQ(hbmpc.Wait(30.0).value_or(-1), 1);
  const std::string out = Slurp(dir + "/hbmpc.log");
  EXPECT_NE(out.find("sim_server exited early; see " + dir + "/out/logs/sim_server.log"),
            std::string::npos)
      << out;
  for (pid_t p : children) EXPECT_NE(kill(p, 0), 0) << "process " << p << " was left behind";
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
