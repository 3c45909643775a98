// The logger with the real stack on a private bus: a recorded `hbmpc run` with a real planner whose
// log reports the task manager's summary exactly (planner timings and reward factors included),
// exports its statuses to CSV that parse back bit for bit, re-simulates every state bit for bit
// and plays through lcm-logplayer on every channel; a recorder stopped with SIGTERM or SIGINT, then
// killed with SIGKILL, checked against the publishers' sequence numbers; and `hbmpc run` telling
// a recording that lost events from a complete one.

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>
#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>
#include <set>
#include <thread>

#include "bus/bus.h"
#include "bus/clock.h"
#include "logger/csv_table.h"
#include "logger/decoded_log.h"
#include "logger/report.h"
#include "tests/logger/recording_support.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"

namespace hbmpc::logger {
namespace {

namespace fs = std::filesystem;
using hbmpc::testing::BinPath;
using hbmpc::testing::Process;
using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::episode_status_t;
using hbmpc_msgs::planner_status_t;
using hbmpc_msgs::robot_state_t;
using recording::ReadText;
using recording::RunToEnd;
using recording::TestDir;

std::string HostName() {
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  return host;
}

// Same bits; NaN matches NaN (a CSV cell "nan" has no sign or payload to compare).
bool SameBits(double a, double b) {
  if (std::isnan(a) && std::isnan(b)) return true;
  return std::memcmp(&a, &b, sizeof a) == 0;
}

// A CSV file as written by `logger export`: a header and rows, cells by column name. Records are
// split on newlines outside quotes (a quoted cell may hold one).
class Csv {
 public:
  explicit Csv(const fs::path& path) {
    const std::string text = ReadText(path);
    std::vector<std::string> records(1);
    bool quoted = false;
    for (char c : text) {
      if (c == '"') quoted = !quoted;
      if (c == '\n' && !quoted) {
        records.emplace_back();
      } else {
        records.back() += c;
      }
    }
    if (records.back().empty()) records.pop_back();
    if (records.empty()) return;
    const std::vector<std::string> header = SplitCsvLine(records.front());
    for (size_t i = 0; i < header.size(); ++i) columns_[header[i]] = i;
    for (size_t r = 1; r < records.size(); ++r) rows_.push_back(SplitCsvLine(records[r]));
  }
  size_t rows() const { return rows_.size(); }
  bool Has(const std::string& column) const { return columns_.count(column) > 0; }
  // The cell, "" when the row has none in that column.
  std::string Cell(size_t row, const std::string& column) const {
    const auto it = columns_.find(column);
    if (it == columns_.end() || it->second >= rows_[row].size()) return "";
    return rows_[row][it->second];
  }
  // The cell parsed whole as a double (fails the test if it is not one).
  double Double(size_t row, const std::string& column) const {
    const std::string cell = Cell(row, column);
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(cell.c_str(), &end);
    EXPECT_TRUE(!cell.empty() && *end == '\0' && errno != ERANGE)
        << "row " << row << ", " << column << ": '" << cell << "'";
    return v;
  }
  int64_t Int(size_t row, const std::string& column) const {
    const std::string cell = Cell(row, column);
    char* end = nullptr;
    const long long v = std::strtoll(cell.c_str(), &end, 10);
    EXPECT_TRUE(!cell.empty() && *end == '\0')
        << "row " << row << ", " << column << ": '" << cell << "'";
    return v;
  }

 private:
  std::map<std::string, size_t> columns_;
  std::vector<std::vector<std::string>> rows_;
};

// The messages of one type on one channel, in log order, with their log timestamps.
template <class T>
std::vector<std::pair<int64_t, const T*>> Messages(const DecodedLog& log,
                                                   const std::string& channel) {
  std::vector<std::pair<int64_t, const T*>> out;
  for (const auto& e : log.events) {
    if (e.channel != channel) continue;
    if (const auto* m = std::get_if<T>(&e.message)) out.emplace_back(e.timestamp, m);
  }
  return out;
}

int64_t ResetEpisodeId(const DecodedLog& log) {
  for (const auto& e : log.events) {
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->command == episode_command_t::RESET) return c->episode_id;
    }
  }
  return -1;
}

// One Push episode of 1 s, lockstep, planned by predictive sampling at its cheapest (2 candidates,
// a 0.2 s horizon, one iteration, one thread: ~2 ms a plan), so that every planner field of the
// summary is a real measurement.
class RecordedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TestDir("run"));
    started_utime_ = bus::WallMicros();
    status_ = RunToEnd(
        {BinPath("hbmpc"), "run", std::string(HBMPC_SOURCE_DIR) + "/scenarios/push.yaml", "--set",
         "planner=sampling", "--set", "episode_seconds=1", "--set",
         "planner_settings.num_candidates=2", "--set", "planner_settings.horizon=0.2", "--set",
         "iterations=1", "--set", "threads=1", "--quiet", "--out", (*dir_ / "out").string()},
        (*dir_ / "hbmpc.log").string(), 300);
    if (status_ == 0) log_ = new DecodedLog(LoadLog((out() / "run.lcmlog").string(), {}));
  }
  static void TearDownTestSuite() {
    delete log_;
    delete dir_;
  }
  void SetUp() override {
    ASSERT_EQ(status_, 0) << ReadText(*dir_ / "hbmpc.log");
    ASSERT_NE(log_, nullptr);
  }
  static fs::path out() { return *dir_ / "out"; }
  static std::string log_path() { return (out() / "run.lcmlog").string(); }
  static nlohmann::json Summary() {
    return nlohmann::json::parse(ReadText(out() / "summary.json"));
  }
  static nlohmann::json Report() {
    const fs::path report_path = *dir_ / "report.json";
    const std::string output = (*dir_ / "report.log").string();
    EXPECT_EQ(
        RunToEnd({BinPath("logger"), "report", log_path(), "--out", report_path.string()}, output),
        0)
        << ReadText(output);
    return nlohmann::json::parse(ReadText(report_path));
  }

  static fs::path* dir_;
  static int status_;
  static int64_t started_utime_;
  static DecodedLog* log_;
};
fs::path* RecordedRun::dir_ = nullptr;
int RecordedRun::status_ = -1;
int64_t RecordedRun::started_utime_ = 0;
DecodedLog* RecordedRun::log_ = nullptr;

TEST_F(RecordedRun, ReportEqualsTheTaskManagersSummary) {
  const nlohmann::json summary = Summary();
  const nlohmann::json report = Report();
  int compared = 0;
  for (const auto& [key, value] : summary.items()) {
    if (std::find(kNotRecomputable.begin(), kNotRecomputable.end(), key) !=
        kNotRecomputable.end()) {
      EXPECT_FALSE(report.contains(key)) << key << " cannot come from a log";
      continue;
    }
    ASSERT_TRUE(report.contains(key)) << key;
    // Same JSON text: the same numbers to the last printed digit.
    EXPECT_EQ(report[key].dump(), value.dump()) << key;
    ++compared;
  }
  EXPECT_GE(compared, 25);
  EXPECT_EQ(summary["env_steps"], 50);
  EXPECT_EQ(report["log"]["sequence_gaps"], 0);

  // The planner's fields are measurements here, not a scripted planner's zeros: equal above only
  // because the report read the same statuses the task manager did.
  EXPECT_EQ(summary["planner"], "sampling");
  EXPECT_GT(summary["planner_iterations"].get<int64_t>(), 0);
  EXPECT_EQ(summary["planner_iterations"], summary["messages"]["planner_status"]);  // 1 per plan
  EXPECT_GT(summary["planner_seconds"].get<double>(), 0.0);
  EXPECT_GT(summary["planner_ms_median"].get<double>(), 0.0);
  EXPECT_GE(summary["planner_ms_p95"].get<double>(), summary["planner_ms_median"].get<double>());
  for (const char* key : {"planner", "planner_iterations", "planner_seconds", "planner_ms_median",
                          "planner_ms_p95"}) {
    EXPECT_EQ(report[key].dump(), summary[key].dump()) << key;
  }
  // The launcher's verdict on the recording: complete (the logger exited 0).
  EXPECT_EQ(summary["recording_complete"], true);
}

// The summary has no reward factors; the task manager published them in every status. The report's
// last_factors must be the last status's, bit for bit, and its score the last status's.
TEST_F(RecordedRun, ReportGivesTheLastLoggedRewardFactors) {
  const nlohmann::json report = Report();
  const int64_t id = ResetEpisodeId(*log_);
  const episode_status_t* last = nullptr;
  for (const auto& [t, s] : Messages<episode_status_t>(*log_, "HBMPC_EPISODE_STATUS")) {
    if (s->episode_id == id) last = s;
  }
  ASSERT_NE(last, nullptr);
  EXPECT_EQ(last->phase, int8_t{episode_status_t::PHASE_ENDED});
  ASSERT_GT(last->num_factors, 0);
  const nlohmann::json& factors = report["last_factors"];
  ASSERT_EQ(factors.size(), static_cast<size_t>(last->num_factors)) << factors.dump();
  bool any_non_zero = false;
  for (int i = 0; i < last->num_factors; ++i) {
    const std::string& name = last->factor_names[i];
    ASSERT_TRUE(factors.contains(name)) << name << " not in " << factors.dump();
    EXPECT_TRUE(SameBits(factors[name].get<double>(), last->factor_values[i]))
        << name << ": report " << FormatDouble(factors[name].get<double>()) << ", logged "
        << FormatDouble(last->factor_values[i]);
    any_non_zero |= last->factor_values[i] != 0.0;
  }
  EXPECT_TRUE(any_non_zero) << factors.dump();
  EXPECT_TRUE(SameBits(report["score"].get<double>(), last->score));
  EXPECT_EQ(report["env_steps"].get<int64_t>(), last->env_step);
}

// The metadata `hbmpc run` had the logger record: the summary's commit, the resolved scenario it
// wrote, the seed, this host, a start time within the run.
TEST_F(RecordedRun, MetadataDescribesTheRun) {
  const hbmpc_msgs::run_metadata_t* m = log_->metadata();
  ASSERT_NE(m, nullptr);
  const std::string commit = Summary()["git_commit"];
  EXPECT_EQ(m->git_commit, commit);
  EXPECT_EQ(m->git_dirty, commit.ends_with("-dirty"));
  EXPECT_EQ(m->config_yaml, ReadText(out() / "scenario.yaml"));
  EXPECT_NE(m->config_yaml.find("planner: sampling"), std::string::npos) << m->config_yaml;
  EXPECT_EQ(m->seeds, std::vector<int64_t>{0});
  EXPECT_EQ(m->host, HostName());
  EXPECT_GE(m->utime, started_utime_);
  // It stamps the first event, before the bus was open; every later one was received after it.
  EXPECT_EQ(log_->events.front().timestamp, m->utime);
  ASSERT_GE(log_->events.size(), 2u);
  EXPECT_LE(m->utime, log_->events[1].timestamp);
}

// `logger export` as a user runs it: the statuses' CSV cells parse back to the logged doubles.
TEST_F(RecordedRun, ExportRoundTripsRewardsFactorsAndTimingsExactly) {
  const fs::path csv_dir = *dir_ / "csv";
  const std::string output = (*dir_ / "export.log").string();
  ASSERT_EQ(RunToEnd({BinPath("logger"), "export", log_path(), "--out", csv_dir.string()}, output),
            0)
      << ReadText(output);

  const auto statuses = Messages<episode_status_t>(*log_, "HBMPC_EPISODE_STATUS");
  const Csv status_csv(csv_dir / "HBMPC_EPISODE_STATUS.csv");
  ASSERT_GE(statuses.size(), 50u);
  ASSERT_EQ(status_csv.rows(), statuses.size());
  int64_t factors_compared = 0;
  bool any_reward = false;
  for (size_t r = 0; r < statuses.size(); ++r) {
    SCOPED_TRACE("episode status row " + std::to_string(r));
    const auto& [timestamp, s] = statuses[r];
    EXPECT_EQ(status_csv.Int(r, "log_timestamp"), timestamp);
    EXPECT_EQ(status_csv.Int(r, "seq"), s->seq);
    EXPECT_EQ(status_csv.Int(r, "env_step"), s->env_step);
    for (const auto& [column, value] :
         std::vector<std::pair<std::string, double>>{{"reward", s->reward},
                                                     {"score", s->score},
                                                     {"target_0", s->target[0]},
                                                     {"target_1", s->target[1]},
                                                     {"target_2", s->target[2]},
                                                     {"fall_time", s->fall_time}}) {
      EXPECT_TRUE(SameBits(status_csv.Double(r, column), value))
          << column << ": '" << status_csv.Cell(r, column) << "', logged " << FormatDouble(value);
    }
    for (int i = 0; i < s->num_factors; ++i) {
      const std::string column = "factor_" + s->factor_names[i];
      EXPECT_TRUE(SameBits(status_csv.Double(r, column), s->factor_values[i]))
          << column << ": '" << status_csv.Cell(r, column) << "', logged "
          << FormatDouble(s->factor_values[i]);
      ++factors_compared;
    }
    any_reward |= s->reward != 0.0;
  }
  EXPECT_GE(factors_compared, 150);  // 3 Push factors × 50 steps at least
  EXPECT_TRUE(any_reward);

  const auto planner = Messages<planner_status_t>(*log_, "HBMPC_PLANNER_STATUS");
  const Csv planner_csv(csv_dir / "HBMPC_PLANNER_STATUS.csv");
  ASSERT_GE(planner.size(), 50u);
  ASSERT_EQ(planner_csv.rows(), planner.size());
  for (size_t r = 0; r < planner.size(); ++r) {
    SCOPED_TRACE("planner status row " + std::to_string(r));
    const auto& [timestamp, p] = planner[r];
    EXPECT_EQ(planner_csv.Int(r, "log_timestamp"), timestamp);
    EXPECT_EQ(planner_csv.Int(r, "answers_state_seq"), p->answers_state_seq);
    EXPECT_EQ(planner_csv.Int(r, "iterations"), p->iterations);
    EXPECT_GT(p->iteration_ms, 0.0);
    std::vector<std::pair<std::string, double>> values = {
        {"iteration_ms", p->iteration_ms},
        {"derivatives_ms", p->derivatives_ms},
        {"backward_pass_ms", p->backward_pass_ms},
        {"rollouts_ms", p->rollouts_ms},
        {"total_return", p->total_return},
        {"regularization", p->regularization},
        {"step_size", p->step_size},
        {"state_prediction_ms", p->state_prediction_ms}};
    for (int i = 0; i < p->num_goals; ++i) values.emplace_back(p->goal_names[i], p->goal_values[i]);
    for (const auto& [column, value] : values) {
      EXPECT_TRUE(SameBits(planner_csv.Double(r, column), value))
          << column << ": '" << planner_csv.Cell(r, column) << "', logged " << FormatDouble(value);
    }
  }
}

// resim compares every state the fresh sim publishes with the log's, up to the last lockstep
// boundary; the count must be every state of the episode the log holds up to there (the sim's
// last state, published after it stopped, is not a boundary's).
TEST_F(RecordedRun, ResimReproducesEveryStateBitForBit) {
  const int64_t id = ResetEpisodeId(*log_);
  std::vector<const robot_state_t*> states;
  for (const auto& [t, s] : Messages<robot_state_t>(*log_, "HBMPC_STATE")) {
    if (s->episode_id == id) states.push_back(s);
  }
  size_t last_boundary = states.size();
  for (size_t i = 0; i < states.size(); ++i) {
    if (states[i]->awaiting_plan) last_boundary = i;
  }
  ASSERT_LT(last_boundary, states.size());
  std::set<int64_t> seqs;  // a lockstep re-send repeats a seq
  for (size_t i = 0; i <= last_boundary; ++i) seqs.insert(states[i]->seq);
  const int64_t want_states = static_cast<int64_t>(seqs.size());
  const int64_t want_step = states[last_boundary]->physics_step;
  EXPECT_GE(want_states, 51);  // the reset state and 50 protocol steps at least
  EXPECT_EQ(want_step, 500);   // 1 s of 2 ms physics steps

  const std::string output = (*dir_ / "resim.log").string();
  EXPECT_EQ(RunToEnd({BinPath("logger"), "--lcm-url", hbmpc::testing::TestBusUrl(7811), "resim",
                      log_path()},
                     output, 300),
            0)
      << ReadText(output);
  const std::string text = ReadText(output);
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      text, m,
      std::regex("REPRODUCED: reproduced (\\d+) states bit for bit up to physics step (\\d+)")))
      << text;
  EXPECT_EQ(std::stoll(m[1]), want_states) << text;
  EXPECT_EQ(std::stoll(m[2]), want_step) << text;
}

// Everything lcm-logplayer (Debian's) plays from the log, counted per channel by a plain LCM
// subscriber of every channel.
TEST_F(RecordedRun, CheckPassesAndLcmLogplayerDeliversEveryEvent) {
  const std::string check_log = (*dir_ / "check.log").string();
  EXPECT_EQ(RunToEnd({BinPath("logger"), "check", log_path()}, check_log), 0)
      << ReadText(check_log);

  // LCM's self-test (each process sends one when it joins the group, and the logger recorded the
  // others') is LCM's traffic: this subscriber's own would be counted with the replayed ones.
  const std::string kSelfTest = "LCM_SELF_TEST";
  std::map<std::string, int64_t> want = log_->per_channel;
  want.erase(kSelfTest);
  ASSERT_GE(want.size(), 6u);
  const std::string url = hbmpc::testing::TestBusUrl(7812);
  // A large socket buffer: what is tested is the player, not how fast this process reads.
  lcm::LCM lcm(url + "&recv_buf_size=8388608");
  ASSERT_TRUE(lcm.good());
  struct Counter {
    std::map<std::string, int64_t> per_channel;
    void OnEvent(const lcm::ReceiveBuffer*, const std::string& channel) { ++per_channel[channel]; }
  } counter;
  lcm.subscribe(".*", &Counter::OnEvent, &counter)->setQueueCapacity(1 << 16);
  while (lcm.handleTimeout(100) > 0) {
  }
  Process player({"/usr/bin/lcm-logplayer", "-l", url, "-s", "1", log_path()},
                 (*dir_ / "logplayer.log").string());
  // The player keeps the recording's own pace, and a loaded machine records a lockstep run slowly:
  // wait for the log's whole span, plus slack.
  const double span_s =
      1e-6 * static_cast<double>(log_->events.back().timestamp - log_->events.front().timestamp);
  auto received = [&] {
    std::map<std::string, int64_t> got = counter.per_channel;
    got.erase(kSelfTest);
    return got;
  };
  const double deadline = bus::MonotonicSeconds() + 30 + span_s;
  while (received() != want && bus::MonotonicSeconds() < deadline) lcm.handleTimeout(20);
  EXPECT_EQ(player.Wait(10), 0) << ReadText(*dir_ / "logplayer.log");
  while (lcm.handleTimeout(100) > 0) {
  }
  EXPECT_GT(span_s, 0.0);
  const std::map<std::string, int64_t> got = received();
  for (const auto& [channel, n] : want) {
    EXPECT_EQ(got.count(channel) ? got.at(channel) : 0, n) << channel;
  }
  for (const auto& [channel, n] : got) {
    EXPECT_TRUE(want.count(channel)) << n << " events on " << channel << ", which the log lacks";
  }
}

struct Recording {
  DecodedLog log;
  std::optional<int> recorder_status;
  int64_t before_start_utime = 0;  // wall clock before the recorder was started
  int64_t up_utime = 0;            // wall clock when its first heartbeat was seen
  std::string config_yaml;         // what --config-file gave it
};

// A lockstep episode of sim_server and the scripted planner, recorded with metadata flags; the sim
// runs 2 s of sim time and exits, then the recorder gets `stop_signal`.
Recording RecordEpisode(const std::string& name, int stop_signal, int port,
                        const std::string& git_commit) {
  const fs::path dir = TestDir(name);
  const std::string url = hbmpc::testing::TestBusUrl(port);
  const std::string path = (dir / "run.lcmlog").string();
  Recording r;
  // Several lines and characters YAML quotes: kept verbatim.
  r.config_yaml = "task: stand\nplanner: scripted\nnote: \"" + name + ", a: b\"\nseed: 3\n";
  std::ofstream(dir / "config.yaml") << r.config_yaml;
  r.before_start_utime = bus::WallMicros();
  Process recorder(
      {BinPath("logger"), "--lcm-url", url, "record", path, "--seed", "3", "--run-id", name,
       "--git-commit", git_commit, "--config-file", (dir / "config.yaml").string()},
      (dir / "logger.log").string());
  bus::Bus bus(url);
  bool logger_up = false;
  bus.Subscribe<hbmpc_msgs::heartbeat_t>(
      "HBMPC_HEARTBEAT", "hb",
      [&](const hbmpc_msgs::heartbeat_t& h) { logger_up |= h.process == "logger"; });
  EXPECT_TRUE(hbmpc::testing::HandleUntil(
      bus, [&] { return logger_up; }, 10));
  r.up_utime = bus::WallMicros();
  Process planner({BinPath("scripted_planner"), "--lcm-url", url, "--scene", "stand"},
                  (dir / "planner.log").string());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const int sim_status = RunToEnd(
      {BinPath("sim_server"), "--lcm-url", url, "--scene", "stand", "--clock", "lockstep",
       "--plan-every", "5", "--publish-every", "5", "--autostart", "--max-sim-seconds", "2"},
      (dir / "sim.log").string(), 120);
  EXPECT_EQ(sim_status, 0);
  planner.Stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  recorder.Signal(stop_signal);
  r.recorder_status = recorder.Wait(10);
  r.log = LoadLog(path, bus::Channels{});
  return r;
}

// A recorder told to stop (SIGTERM or SIGINT) exits 0 and leaves a whole log: its metadata first,
// every field as given or found, and every message the publishers numbered.
void ExpectACompleteRecording(const Recording& r, const std::string& run_id,
                              const std::string& git_commit, bool dirty) {
  EXPECT_EQ(r.recorder_status, std::optional<int>(0));
  const DecodedLog& log = r.log;
  EXPECT_EQ(log.file.truncated_tail_bytes, 0);
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.front().type, MessageType::kRunMetadata);
  const hbmpc_msgs::run_metadata_t* m = log.metadata();
  ASSERT_NE(m, nullptr);
  EXPECT_EQ(m->run_id, run_id);
  EXPECT_EQ(m->git_commit, git_commit);
  EXPECT_EQ(m->git_dirty, dirty);
  EXPECT_EQ(m->config_yaml, r.config_yaml);
  EXPECT_EQ(m->seeds, std::vector<int64_t>{3});
  EXPECT_EQ(m->num_seeds, 1);
  EXPECT_EQ(m->host, HostName());
  EXPECT_FALSE(m->host.empty());
  // The start time: after the recorder was started, before it was seen listening.
  EXPECT_GE(m->utime, r.before_start_utime);
  EXPECT_LE(m->utime, r.up_utime);
  EXPECT_EQ(m->hbmpc_version, HBMPC_VERSION);
  EXPECT_EQ(m->mujoco_version, std::string(mj_versionString()));
  // 2 s of 2 ms steps, a state every 5 steps: 200 boundaries plus the start state, each numbered
  // by the sim from 0 — all of them in the log, none missing.
  const StreamCount& states = log.sequences.streams().at("HBMPC_STATE");
  EXPECT_EQ(states.first_seq, 0);
  EXPECT_GE(states.last_seq, 200);
  EXPECT_EQ(states.gaps, 0);
  EXPECT_EQ(states.received - states.repeats, states.last_seq + 1);
  const StreamCount& plans = log.sequences.streams().at("HBMPC_PLAN");
  EXPECT_EQ(plans.first_seq, 0);
  EXPECT_EQ(plans.gaps, 0);
  EXPECT_EQ(plans.received, plans.last_seq + 1);
  EXPECT_EQ(log.sequences.total_gaps(), 0);
  EXPECT_EQ(log.undecodable_count(), 0);
  EXPECT_EQ(log.eventnum_gaps, 0);
  EXPECT_EQ(log.timestamps_backwards, 0);
}

TEST(Recorder, SigtermWritesEveryMessageThePublishersNumbered) {
  const Recording r = RecordEpisode("sigterm", SIGTERM, 7813, "0123456789ab-dirty");
  ExpectACompleteRecording(r, "sigterm", "0123456789ab-dirty", /*dirty=*/true);
}

// Ctrl-C on a logger run by hand.
TEST(Recorder, SigintWritesEveryMessageThePublishersNumbered) {
  const Recording r = RecordEpisode("sigint", SIGINT, 7815, "v1.2-3-g0123456789ab");
  ExpectACompleteRecording(r, "sigint", "v1.2-3-g0123456789ab", /*dirty=*/false);
}

TEST(Recorder, SigkillLeavesALogReadableUpToItsLastCompleteEvent) {
  const Recording r = RecordEpisode("sigkill", SIGKILL, 7814, "0123456789ab");
  EXPECT_EQ(r.recorder_status, std::optional<int>(128 + SIGKILL));
  const DecodedLog& log = r.log;
  ASSERT_FALSE(log.events.empty());
  EXPECT_EQ(log.events.front().type, MessageType::kRunMetadata);
  // What reached the disk is a prefix of the run: numbered from 0, nothing missing inside it.
  EXPECT_EQ(log.events.front().eventnum, 0);
  EXPECT_EQ(log.eventnum_gaps, 0);
  EXPECT_EQ(log.undecodable_count(), 0);
  EXPECT_EQ(log.sequences.total_gaps(), 0);
  EXPECT_GT(log.per_channel.count("HBMPC_STATE"), 0u);
}

// `hbmpc run` with a logger that exits 1, as the logger does when it dropped events (a real drop
// needs a queue of 65536 events overrun): the episode's result stands (exit 0), and the summary and
// the output say the recording is not the whole run. The launcher finds its processes beside its
// own executable, so a copy of it sits in a folder with the real ones linked in and the logger
// wrapped.
TEST(HbmpcRun, ALoggerThatExitsNonZeroMarksTheRecordingIncomplete) {
  const fs::path dir = TestDir("incomplete_recording");
  const fs::path bin = dir / "bin";
  fs::create_directories(bin);
  fs::copy_file(BinPath("hbmpc"), bin / "hbmpc");
  for (const char* name : {"sim_server", "task_manager", "scripted_planner", "mpc_server"}) {
    fs::create_symlink(BinPath(name), bin / name);
  }
  {
    std::ofstream wrapper(bin / "logger");
    wrapper << "#!/bin/sh\n"
               "# The real logger, stopped as the launcher stops it; then exit 1.\n"
            << "'" << BinPath("logger") << "' \"$@\" &\n"
            << "child=$!\n"
               "trap 'kill -TERM \"$child\"' TERM INT\n"
               "wait \"$child\"\n"
               "wait \"$child\"\n"
               "exit 1\n";
  }
  fs::permissions(bin / "logger", fs::perms::owner_all, fs::perm_options::add);
  const std::string output = (dir / "hbmpc.log").string();
  ASSERT_EQ(
      RunToEnd({(bin / "hbmpc").string(), "run",
                std::string(HBMPC_SOURCE_DIR) + "/scenarios/push.yaml", "--set", "planner=scripted",
                "--set", "episode_seconds=0.5", "--quiet", "--out", (dir / "out").string()},
               output, 300),
      0)
      << ReadText(output);
  const nlohmann::json summary = nlohmann::json::parse(ReadText(dir / "out/summary.json"));
  EXPECT_EQ(summary["recording_complete"], false);
  EXPECT_EQ(summary["env_steps"], 25);  // the episode itself is whole
  const std::string text = ReadText(output);
  EXPECT_NE(text.find("run.lcmlog is not a complete recording of the run: the logger exited with "
                      "status 1 (0 events dropped, 0 write errors)"),
            std::string::npos)
      << text;
  EXPECT_NE(text.find("logs/logger.log"), std::string::npos) << text;
  // The log the wrapped logger wrote is still a log of the run.
  EXPECT_TRUE(fs::exists(dir / "out/run.lcmlog"));
}

}  // namespace
}  // namespace hbmpc::logger
