// Fault scenario 7 (issue 8): hostile input on every channel while a whole system runs — the sim
// (realtime, slowed), mpc_server (iLQG), the task manager and the logger. 10 000 messages of random
// bytes per channel, truncated encodings, declared array sizes far beyond the bytes sent, NaN and
// Inf, wrong model fingerprints: every process stays up and keeps its heartbeat, its memory stays
// bounded, and every undecodable message is counted exactly by every process that subscribes to
// its channel. Sending is paced so that no socket buffer overflows (the counts must be exact).
// The decodable-but-wrong kinds go to the three channels a process acts on: states (planner, task
// manager), plans (sim) and episode commands (sim, planner); on plans and commands, which no other
// traffic gets wrong, each rejection counter rises by exactly the number sent.
// The live viewer (under Xvfb, where xvfb-run is installed) is sent episode statuses whose task is
// a path or an unknown name: it counts and ignores them, opens no file they name, and keeps
// drawing the scene it has.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "hbmpc_msgs/episode_command_t.hpp"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/heartbeat_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/fingerprint.h"
#include "model/model.h"
#include "model/scenes.h"
#include "tests/reliability/run_dir.h"
#include "tests/support/bus_wait.h"
#include "tests/support/heartbeat_counter.h"
#include "tests/support/process.h"

namespace hbmpc {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::episode_status_t;
using hbmpc_msgs::heartbeat_t;
using hbmpc_msgs::plan_t;
using hbmpc_msgs::robot_state_t;
using reliability::FreshDir;
using reliability::NothingLeftBehind;
using reliability::Slurp;
using testing::BinPath;
using testing::Counter;
using testing::HandleUntil;
using testing::Process;

// Resident memory of a process (MB), from /proc.
double RssMb(int pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stod(line.substr(6)) / 1024.0;
  }
  return NAN;
}

template <class T>
std::vector<uint8_t> Encode(const T& m) {
  std::vector<uint8_t> bytes(static_cast<size_t>(m.getEncodedSize()));
  m.encode(bytes.data(), 0, static_cast<int>(bytes.size()));
  return bytes;
}

// The encoding of m with one array count declared as 2^31 − 1 and the bytes unchanged otherwise.
// `fewer` is m with that count one lower: the first byte where the encodings differ is the count's
// lowest (the field is 4 bytes, big-endian, and the count must not be a multiple of 256).
template <class T>
std::vector<uint8_t> WithHugeCount(const T& m, const T& fewer) {
  std::vector<uint8_t> bytes = Encode(m);
  const std::vector<uint8_t> fewer_bytes = Encode(fewer);
  size_t at = 8;  // past the fingerprint
  while (at < fewer_bytes.size() && fewer_bytes[at] == bytes[at]) ++at;
  EXPECT_LT(at, fewer_bytes.size());
  EXPECT_GE(at, 3u);
  if (at >= fewer_bytes.size() || at < 3) return bytes;
  bytes[at - 3] = 0x7f;
  bytes[at - 2] = 0xff;
  bytes[at - 1] = 0xff;
  bytes[at] = 0xff;
  return bytes;
}

// UDP datagrams the kernel dropped on full receive buffers in this network namespace (the test's
// private one): what no process can count itself.
int64_t UdpReceiveBufferErrors() {
  std::ifstream in("/proc/net/snmp");
  std::string names, values;
  while (std::getline(in, names) && std::getline(in, values)) {
    if (names.rfind("Udp:", 0) != 0) continue;
    std::istringstream name_fields(names), value_fields(values);
    std::string name, value;
    while (name_fields >> name && value_fields >> value) {
      if (name == "RcvbufErrors") return std::stoll(value);
    }
  }
  return -1;
}

// Counters whose names start with prefix, summed.
int64_t CountersStartingWith(const heartbeat_t& h, const std::string& prefix) {
  int64_t sum = 0;
  for (int i = 0; i < h.num_counters; ++i) {
    if (h.counter_names[i].rfind(prefix, 0) == 0) sum += h.counter_values[i];
  }
  return sum;
}

TEST(HostileInput, EveryProcessSurvivesCountsAndStaysBounded) {
  const std::string dir = FreshDir("hostile");
  const std::string url = testing::TestBusUrl(7896);
  bus::Bus bus(url);
  std::map<std::string, heartbeat_t> beats;
  std::optional<robot_state_t> last_state;
  std::optional<plan_t> last_plan;
  bus.Subscribe<heartbeat_t>(
      "HBMPC_HEARTBEAT", "heartbeat", [&](const heartbeat_t& h) { beats[h.process] = h; }, 100000);
  bus.Subscribe<robot_state_t>(
      "HBMPC_STATE", "state",
      [&](const robot_state_t& s) {
        if (s.episode_id == 1) last_state = s;
      },
      100000);
  bus.Subscribe<plan_t>(
      "HBMPC_PLAN", "plan",
      [&](const plan_t& p) {
        if (p.episode_id == 1) last_plan = p;
      },
      1000);

  Process logger({BinPath("logger"), "--lcm-url", url, "record", dir + "/run.lcmlog"},
                 dir + "/logger.log");
  // The sim with a large socket buffer (capped by net.core.rmem_max), as the logger asks for its
  // own: with the kernel's default (≈ 200 KB) two or three of iLQG's 60 KB plans fill it, and while
  // the loaded machine starves the sim for a few tenths of a second, hostile plans sent meanwhile
  // were dropped by the kernel, uncounted (11 and 5 of 500 in two of nine runs; RcvbufErrors 5 in
  // /proc/net/snmp for the second).
  Process sim(
      {BinPath("sim_server"), "--lcm-url", url + "&recv_buf_size=8388608", "--clock", "realtime",
       "--realtime-rate", "0.25", "--publish-every", "10", "--heartbeat-period", "0.2"},
      dir + "/sim_server.log");
  Process planner({BinPath("mpc_server"), "--lcm-url", url, "--planner", "ilqg", "--mode",
                   "realtime", "--task", "stand", "--threads", "1", "--setting", "horizon=0.2"},
                  dir + "/mpc_server.log");
  Process manager({BinPath("task_manager"), "--lcm-url", url, "--task", "stand", "--protocol",
                   "extended", "--episode-seconds", "60", "--clock", "realtime", "--wait-for",
                   "sim_server,mpc_server", "--summary-json", dir + "/summary.json"},
                  dir + "/task_manager.log");
  ASSERT_TRUE(HandleUntil(
      bus, [&] { return last_state && last_state->time > 0.5; }, 60.0))
      << Slurp(dir + "/task_manager.log");
  const std::map<std::string, int> pids = {{"sim_server", sim.pid()},
                                           {"mpc_server", planner.pid()},
                                           {"task_manager", manager.pid()},
                                           {"logger", logger.pid()}};
  std::map<std::string, double> rss_before;
  for (const auto& [name, pid] : pids) rss_before[name] = RssMb(pid);

  // Paced: 10 messages, then whatever the test's own bus holds, then 25 ms — slow enough that a
  // planner busy with an iteration (LCM queues at most 100 commands for it meanwhile) drops none.
  lcm::LCM raw(url);
  int sent = 0;
  auto pace = [&] {
    if (++sent % 10 == 0) {
      bus.HandlePending();
      usleep(25000);
    }
  };
  std::mt19937 rng(7);
  // 10 000 messages of random bytes, spread over every channel in turn.
  constexpr int kRandom = 10000;
  const std::vector<std::string> channels = {
      "HBMPC_STATE",          "HBMPC_PLAN",      "HBMPC_EPISODE_COMMAND", "HBMPC_EPISODE_STATUS",
      "HBMPC_PLANNER_STATUS", "HBMPC_HEARTBEAT", "HBMPC_RUN_METADATA",    "HBMPC_DISTURBANCE"};
  std::map<std::string, int> random_on;
  for (int i = 0; i < kRandom; ++i) {
    const std::string& channel = channels[i % channels.size()];
    std::vector<uint8_t> junk(1 + rng() % 1400);
    for (auto& b : junk) b = static_cast<uint8_t>(rng());
    raw.publish(channel, junk.data(), static_cast<unsigned>(junk.size()));
    ++random_on[channel];
    pace();
  }
  // A real state, then hostile variants of it: cut short, a declared qpos count of 2^31 − 1 with
  // the bytes of a normal one (the count field follows the fixed-size header fields; found by
  // re-encoding with a different count), NaN and Inf, a foreign model fingerprint.
  ASSERT_TRUE(last_state);
  const robot_state_t good = *last_state;
  const std::vector<uint8_t> good_bytes = Encode(good);
  constexpr int kEach = 100;
  int truncated = 0, huge = 0;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", good_bytes.data(),
                static_cast<unsigned>(1 + rng() % (good_bytes.size() - 1)));
    ++truncated;
    pace();
  }
  robot_state_t shorter = good;
  shorter.nq = good.nq - 1;
  shorter.qpos.pop_back();
  const std::vector<uint8_t> huge_bytes = WithHugeCount(good, shorter);
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", huge_bytes.data(), static_cast<unsigned>(huge_bytes.size()));
    ++huge;
    pace();
  }
  robot_state_t nan_state = good, inf_state = good, foreign = good;
  nan_state.qpos[7] = std::nan("");
  inf_state.qvel[2] = INFINITY;
  foreign.model_fingerprint ^= 0x5a5a;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_STATE", &nan_state);
    raw.publish("HBMPC_STATE", &inf_state);
    raw.publish("HBMPC_STATE", &foreign);
    pace();
  }

  // The same on the plan channel, from a real plan of the running episode (answering a state the
  // sim published, so that only what was broken is wrong with it), cut to one feedback knot:
  // iLQG's full plan is ~60 KB, and a burst of those would overflow the sim's socket buffer.
  ASSERT_TRUE(last_plan);
  plan_t plan = *last_plan;
  ASSERT_GE(plan.num_knots, 2);
  ASSERT_NE(plan.num_knots % 256, 0);
  plan.num_feedback_knots = 1;
  plan.num_gain_knots = 1;
  plan.qpos_ref.resize(1);
  plan.qvel_ref.resize(1);
  plan.act_ref.resize(1);
  plan.gains.resize(1);
  const std::vector<uint8_t> plan_bytes = Encode(plan);
  plan_t fewer_knots = plan;
  fewer_knots.num_knots -= 1;
  fewer_knots.knot_times.pop_back();
  fewer_knots.actions.pop_back();
  const std::vector<uint8_t> huge_plan = WithHugeCount(plan, fewer_knots);
  plan_t nan_plan = plan, inf_plan = plan, foreign_plan = plan;
  nan_plan.actions[1][3] = std::nan("");
  inf_plan.gains[0][2][5] = INFINITY;
  foreign_plan.model_fingerprint ^= 0x5a5a;
  int plans_truncated = 0, plans_huge = 0;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_PLAN", plan_bytes.data(),
                static_cast<unsigned>(1 + rng() % (plan_bytes.size() - 1)));
    ++plans_truncated;
    raw.publish("HBMPC_PLAN", huge_plan.data(), static_cast<unsigned>(huge_plan.size()));
    ++plans_huge;
    pace();
    raw.publish("HBMPC_PLAN", &nan_plan);
    raw.publish("HBMPC_PLAN", &inf_plan);
    raw.publish("HBMPC_PLAN", &foreign_plan);
    pace();
  }

  // And on the command channel. Commands carry no model fingerprint; the closest kind is a command
  // for another episode. A SET_TARGET like the task manager's re-announcement (no target) with a
  // NaN cost parameter, a RESET of the running episode with an infinite reset noise, a START for
  // an episode nobody runs, a SET_TARGET of another episode; and, cut short or with a huge
  // parameter count, a SET_TARGET with one.
  episode_command_t command{};
  command.utime = bus::WallMicros();
  command.episode_id = good.episode_id;
  command.command = episode_command_t::SET_TARGET;
  command.task = "stand";
  command.cost = "shaped";
  command.target[0] = command.target[1] = command.target[2] = std::nan("");
  command.num_params = 1;
  command.param_names = {"weight.posture"};
  command.param_values = {0.5};
  const std::vector<uint8_t> command_bytes = Encode(command);
  episode_command_t no_params = command;
  no_params.num_params = 0;
  no_params.param_names.clear();
  no_params.param_values.clear();
  const std::vector<uint8_t> huge_command = WithHugeCount(command, no_params);
  episode_command_t nan_parameter = command;
  nan_parameter.param_values = {std::nan("")};
  episode_command_t inf_reset = no_params;
  inf_reset.command = episode_command_t::RESET;
  inf_reset.keyframe = "home";
  inf_reset.reset_noise = INFINITY;
  episode_command_t other_episode = no_params;
  other_episode.command = episode_command_t::START;
  other_episode.episode_id = good.episode_id + 1000;
  episode_command_t other_target = command;  // a valid parameter, but for another episode
  other_target.episode_id = good.episode_id + 1000;
  int commands_truncated = 0, commands_huge = 0;
  for (int i = 0; i < kEach; ++i) {
    raw.publish("HBMPC_EPISODE_COMMAND", command_bytes.data(),
                static_cast<unsigned>(1 + rng() % (command_bytes.size() - 1)));
    ++commands_truncated;
    raw.publish("HBMPC_EPISODE_COMMAND", huge_command.data(),
                static_cast<unsigned>(huge_command.size()));
    ++commands_huge;
    pace();
    raw.publish("HBMPC_EPISODE_COMMAND", &nan_parameter);
    raw.publish("HBMPC_EPISODE_COMMAND", &inf_reset);
    raw.publish("HBMPC_EPISODE_COMMAND", &other_episode);
    raw.publish("HBMPC_EPISODE_COMMAND", &other_target);
    pace();
  }

  // Still up, still beating, bounded, and every undecodable message counted where it arrived.
  const int64_t flood_end = bus::WallMicros();
  ASSERT_TRUE(HandleUntil(
      bus,
      [&] {
        for (const auto& [name, pid] : pids) {
          if (!beats.count(name) || beats[name].utime < flood_end + 300000) return false;
        }
        return true;
      },
      20.0))
      << "a process stopped beating after the flood";
  for (Process* p : {&sim, &planner, &manager, &logger}) EXPECT_TRUE(p->Running());
  for (const auto& [name, pid] : pids) {
    const double grown = RssMb(pid) - rss_before[name];
    std::printf("%s: RSS %.1f MB before, grew %.1f MB\n", name.c_str(), rss_before[name], grown);
    EXPECT_LT(grown, 32.0) << name;
  }
  std::printf("UDP receive buffer errors in the namespace: %lld\n",
              static_cast<long long>(UdpReceiveBufferErrors()));
  const int64_t state_junk = random_on["HBMPC_STATE"] + truncated + huge;
  const int64_t plan_junk = random_on["HBMPC_PLAN"] + plans_truncated + plans_huge;
  const int64_t command_junk =
      random_on["HBMPC_EPISODE_COMMAND"] + commands_truncated + commands_huge;
  EXPECT_EQ(Counter(beats["sim_server"], "plan_undecodable"), plan_junk);
  EXPECT_EQ(Counter(beats["sim_server"], "command_undecodable"), command_junk);
  EXPECT_EQ(Counter(beats["mpc_server"], "state_undecodable"), state_junk);
  EXPECT_EQ(Counter(beats["mpc_server"], "command_undecodable"), command_junk);
  // The plans and commands that decode but are wrong: the real ones never are, so each counter is
  // exactly what was sent. The sim reads no cost parameters, so the NaN one is not its concern;
  // the planner reads no reset noise, but refuses a RESET the sim refuses.
  EXPECT_EQ(Counter(beats["sim_server"], "plan_rejected_non_finite"), 2 * kEach);
  EXPECT_EQ(Counter(beats["sim_server"], "plan_rejected_wrong_model"), kEach);
  EXPECT_EQ(Counter(beats["sim_server"], "command_rejected_bad_value"), kEach);
  EXPECT_EQ(Counter(beats["sim_server"], "command_rejected_other_episode"), 2 * kEach);
  EXPECT_EQ(Counter(beats["mpc_server"], "command_rejected_bad_value"), 2 * kEach);
  EXPECT_EQ(Counter(beats["mpc_server"], "command_rejected_other_episode"), kEach);
  EXPECT_EQ(CountersStartingWith(beats["mpc_server"], "command_rejected_"), 3 * kEach);
  EXPECT_EQ(Counter(beats["mpc_server"], "cost_parameters_set"), 0);
  EXPECT_EQ(Counter(beats["task_manager"], "state_undecodable"), state_junk);
  EXPECT_EQ(Counter(beats["task_manager"], "heartbeat_undecodable"), random_on["HBMPC_HEARTBEAT"]);
  EXPECT_EQ(Counter(beats["task_manager"], "planner_status_undecodable"),
            random_on["HBMPC_PLANNER_STATUS"]);
  EXPECT_EQ(Counter(beats["task_manager"], "disturbance_undecodable"),
            random_on["HBMPC_DISTURBANCE"]);
  // The decodable but wrong states are refused, not used (counted under their own reasons).
  const int64_t planner_rejected = CountersStartingWith(beats["mpc_server"], "state_rejected_");
  const int64_t manager_rejected = CountersStartingWith(beats["task_manager"], "state_rejected_");
  EXPECT_GE(planner_rejected, 3 * kEach);
  EXPECT_GE(manager_rejected, 3 * kEach);
  std::printf("rejected decodable states: planner %lld, task manager %lld (sent %d)\n",
              static_cast<long long>(planner_rejected), static_cast<long long>(manager_rejected),
              3 * kEach);
  // The episode goes on: the sim keeps stepping under plans.
  const double time_after = last_state ? last_state->time : 0.0;
  HandleUntil(
      bus, [] { return false; }, 1.0);
  EXPECT_GT(last_state->time, time_after);

  manager.Signal(SIGTERM);
  EXPECT_EQ(manager.Wait(10.0).value_or(-1), 0);
  EXPECT_EQ(planner.Stop(), 0);
  EXPECT_EQ(sim.Stop(), 0);
  logger.Signal(SIGTERM);
  logger.Wait(10.0);
  EXPECT_TRUE(NothingLeftBehind(dir));
}

bool OnPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// The number after "<name> " in the viewer's last "counters:" line; -1 when there is none.
int64_t ViewerCounter(const std::string& log, const std::string& name) {
  const size_t line = log.rfind("counters: ");
  if (line == std::string::npos) return -1;
  const size_t at = log.find(name + " ", line);
  if (at == std::string::npos || at > log.find('\n', line)) return -1;
  return std::stoll(log.substr(at + name.size() + 1));
}

int Occurrences(const std::string& text, const std::string& what) {
  int n = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// Names in a message are looked up only in the table of shipped scenes. The viewer draws `stand`
// from a good status, then hears statuses whose task climbs out of the folder, names an absolute
// file (one that does not exist, and a real MJCF the old viewer would have compiled and drawn) or
// names nothing shipped: it stays up, opens none of them, counts every one, and then draws a
// stand state as if nothing had happened. Without the table it would have exited at "nope".
TEST(HostileInput, LiveViewerCountsAndIgnoresStatusesNamingNoShippedScene) {
  if (!OnPath("xvfb-run")) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb)";
  const std::string dir = FreshDir("viewer");
  const std::string url = testing::TestBusUrl(7895);
  const std::string real_file = dir + "/x.xml";
  {
    std::ofstream xml(real_file);
    xml << "<mujoco><worldbody><geom size=\"1\"/></worldbody></mujoco>\n";
  }
  const std::string log_path = dir + "/viewer.log";
  const std::string snapshot = dir + "/live.png";
  Process viewer({"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 640x480x24", BinPath("viewer"),
                  "live", "--lcm-url", url, "--width", "320", "--height", "240", "--no-traces",
                  "--snapshot", snapshot, "--wait", "120"},
                 log_path);
  lcm::LCM raw(url);
  ASSERT_TRUE(raw.good());
  episode_status_t status{};
  status.episode_id = 1;
  status.phase = episode_status_t::PHASE_RUNNING;
  status.task = "stand";
  status.protocol = "humanoidbench";
  // Xvfb, the window, then the scene: the good status again until the viewer says it draws it.
  bool drawing = false;
  for (int i = 0; i < 240 && !drawing && viewer.Running(); ++i) {
    status.utime = bus::WallMicros();
    raw.publish("HBMPC_EPISODE_STATUS", &status);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    drawing = Slurp(log_path).find("drawing scene 'stand'") != std::string::npos;
  }
  ASSERT_TRUE(drawing) << Slurp(log_path);

  // The first frames of a new scene keep a software-rendered viewer from the bus for a second or
  // two (its queue holds 4 statuses, the oldest dropped first): let it settle on good statuses.
  for (int i = 0; i < 6; ++i) {
    status.utime = bus::WallMicros();
    raw.publish("HBMPC_EPISODE_STATUS", &status);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
  // Then one at a time, 300 ms apart, so that only a viewer kept from the bus for over a second
  // could drop one, and the count must be exact. (Right after its first frame, bursts of 4 a
  // second apart lost a whole burst, and single statuses the first three, at load 3.)
  const std::vector<std::string> hostile = {"../../etc/passwd", "/tmp/x.xml", real_file, "nope"};
  constexpr int kRounds = 3;
  for (int round = 0; round < kRounds; ++round) {
    for (const std::string& task : hostile) {
      episode_status_t bad = status;
      bad.utime = bus::WallMicros();
      bad.task = task;
      raw.publish("HBMPC_EPISODE_STATUS", &bad);
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
    }
  }
  ASSERT_TRUE(viewer.Running()) << Slurp(log_path);

  // Still drawing stand: a stand state is what it snapshots, and then it exits with 0.
  const model::ModelPtr m = model::LoadModel(model::ShippedScene("stand").value());
  const model::DataPtr d = model::MakeData(m.get());
  mj_resetDataKeyframe(m.get(), d.get(), 0);
  mj_forward(m.get(), d.get());
  robot_state_t state{};
  state.model_fingerprint = model::InterfaceFingerprint(m.get());
  state.episode_id = 1;
  state.nq = m->nq;
  state.qpos.assign(d->qpos, d->qpos + m->nq);
  state.nv = m->nv;
  state.qvel.assign(d->qvel, d->qvel + m->nv);
  state.nu = m->nu;
  state.ctrl.assign(d->ctrl, d->ctrl + m->nu);
  state.nsensordata = m->nsensordata;
  state.sensordata.assign(d->sensordata, d->sensordata + m->nsensordata);
  for (int i = 0; i < 100 && viewer.Running(); ++i) {
    state.utime = 2000 * i;
    state.seq = i;
    raw.publish("HBMPC_STATE", &state);
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  ASSERT_EQ(viewer.Wait(30).value_or(-1), 0) << Slurp(log_path);
  const std::string log = Slurp(log_path);
  EXPECT_TRUE(std::filesystem::exists(snapshot)) << log;
  EXPECT_EQ(Occurrences(log, "drawing scene"), 1) << log;
  EXPECT_NE(log.find("ignored an episode status naming task '../../etc/passwd'"), std::string::npos)
      << log;
  const int64_t sent = kRounds * static_cast<int64_t>(hostile.size());
  EXPECT_EQ(ViewerCounter(log, "status_rejected_unknown_task"), sent) << log;
  EXPECT_TRUE(NothingLeftBehind(dir));
}

}  // namespace
}  // namespace hbmpc
