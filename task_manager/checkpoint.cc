#include "task_manager/checkpoint.h"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "rewards/reward.h"
#include "task_manager/protocol.h"
#include "task_manager/walk_schedule.h"

namespace hbmpc::task_manager {
namespace {

using nlohmann::json;

constexpr int kFormat = 2;

json Num(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  return v;
}

json Nums(const std::vector<double>& v, size_t from = 0) {
  json out = json::array();
  for (size_t i = from; i < v.size(); ++i) out.push_back(Num(v[i]));
  return out;
}

// Reads field `key` of j, naming it (with its parent's path) when missing or of the wrong type.
class Reader {
 public:
  Reader(const json& j, std::string path) : j_(j), path_(std::move(path)) {}

  const json& At(const std::string& key) const {
    if (!j_.is_object() || !j_.contains(key)) Fail(key, "is missing");
    return j_.at(key);
  }
  double Double(const std::string& key) const { return ToDouble(At(key), key); }
  int64_t Int(const std::string& key) const {
    const json& v = At(key);
    if (!v.is_number_integer()) Fail(key, "must be an integer");
    return v.get<int64_t>();
  }
  uint64_t Unsigned(const std::string& key) const {
    const json& v = At(key);
    if (!v.is_number_unsigned()) Fail(key, "must be an unsigned integer");
    return v.get<uint64_t>();
  }
  std::string String(const std::string& key) const {
    const json& v = At(key);
    if (!v.is_string()) Fail(key, "must be a string");
    return v.get<std::string>();
  }
  std::vector<double> Doubles(const std::string& key) const {
    const json& v = At(key);
    if (!v.is_array()) Fail(key, "must be an array");
    std::vector<double> out;
    out.reserve(v.size());
    for (const json& x : v) out.push_back(ToDouble(x, key));
    return out;
  }
  Reader Child(const std::string& key) const {
    if (!At(key).is_object()) Fail(key, "must be an object");
    return Reader(At(key), path_ + key + ".");
  }
  const json& raw() const { return j_; }

  [[noreturn]] void Fail(const std::string& key, const std::string& what) const {
    throw std::invalid_argument("field '" + path_ + key + "' " + what);
  }

 private:
  double ToDouble(const json& v, const std::string& key) const {
    if (v.is_number()) return v.get<double>();
    if (v.is_string()) {
      const std::string s = v.get<std::string>();
      if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
      if (s == "inf") return std::numeric_limits<double>::infinity();
      if (s == "-inf") return -std::numeric_limits<double>::infinity();
    }
    Fail(key, "must be a number (or \"nan\", \"inf\", \"-inf\"), got " + v.dump());
  }

  const json& j_;
  std::string path_;
};

json ProgressToJson(const EpisodeProgress& p, size_t rewards_from) {
  return {
      {"env_step", p.env_step},
      {"missed", p.missed},
      {"target_draws", p.target_draws},
      {"walk_goal_index", p.walk_goal_index},
      {"score", Num(p.score)},
      {"squared_velocity_sum", Num(p.squared_velocity_sum)},
      {"fall_time", Num(p.fall_time)},
      {"min_pelvis_height", Num(p.min_pelvis_height)},
      {"targets_reached", p.targets_reached},
      {"last_reward", Num(p.last.reward)},
      {"last_factors", Nums({p.last.factors.begin(), p.last.factors.end()})},
      {"rewards", Nums(p.rewards, rewards_from)},
      {"ended_by", static_cast<int>(p.ended_by)},
      {"reason", p.reason},
  };
}

EpisodeProgress ProgressFromJson(const Reader& r) {
  EpisodeProgress p;
  p.env_step = r.Int("env_step");
  p.missed = r.Int("missed");
  p.target_draws = r.Int("target_draws");
  p.walk_goal_index = static_cast<int>(r.Int("walk_goal_index"));
  p.score = r.Double("score");
  p.squared_velocity_sum = r.Double("squared_velocity_sum");
  p.fall_time = r.Double("fall_time");
  p.min_pelvis_height = r.Double("min_pelvis_height");
  p.targets_reached = static_cast<int>(r.Int("targets_reached"));
  p.last.reward = r.Double("last_reward");
  const std::vector<double> factors = r.Doubles("last_factors");
  if (factors.size() != p.last.factors.size()) {
    r.Fail("last_factors", "must have " + std::to_string(p.last.factors.size()) + " entries");
  }
  std::copy(factors.begin(), factors.end(), p.last.factors.begin());
  p.rewards = r.Doubles("rewards");
  const int64_t ended_by = r.Int("ended_by");
  if (ended_by < 0 || ended_by > static_cast<int>(EndedBy::kDiverged)) {
    r.Fail("ended_by", "must be 0..6 (episode_status_t's ENDED_* constants)");
  }
  p.ended_by = static_cast<EndedBy>(ended_by);
  p.reason = r.String("reason");
  return p;
}

json DisturbancesToJson(const std::vector<DisturbanceRecord>& v) {
  json out = json::array();
  for (const DisturbanceRecord& d : v) {
    out.push_back({{"kind", d.kind},
                   {"source", d.source},
                   {"source_index", d.source_index},
                   {"start_time", Num(d.start_time)},
                   {"impulse", Num(d.impulse)}});
  }
  return out;
}

// Absent in a checkpoint written before disturbances were counted: none.
std::vector<DisturbanceRecord> DisturbancesFromJson(const Reader& r) {
  std::vector<DisturbanceRecord> out;
  if (!r.raw().contains("disturbances")) return out;
  const json& list = r.At("disturbances");
  if (!list.is_array()) r.Fail("disturbances", "must be an array");
  for (size_t i = 0; i < list.size(); ++i) {
    const Reader d(list[i], "report.disturbances[" + std::to_string(i) + "].");
    const int64_t kind = d.Int("kind");
    if (kind != 1 && kind != 2) d.Fail("kind", "must be 1 (PUSH) or 2 (KICK)");
    out.push_back({.kind = static_cast<int8_t>(kind),
                   .source = d.String("source"),
                   .source_index = static_cast<int32_t>(d.Int("source_index")),
                   .start_time = d.Double("start_time"),
                   .impulse = d.Double("impulse")});
  }
  return out;
}

json ReportToJson(const TaskManagerReport& r, size_t planner_ms_from) {
  return {
      {"disturbances", DisturbancesToJson(r.disturbances)},
      {"planner_ms", Nums(r.planner_ms, planner_ms_from)},
      {"planner_iterations", r.planner_iterations},
      {"planner_seconds", Num(r.planner_seconds)},
      {"planner", r.planner},
      {"messages", r.messages},
      {"state_gaps", r.state_gaps},
  };
}

TaskManagerReport ReportFromJson(const Reader& r) {
  TaskManagerReport report;
  report.planner_ms = r.Doubles("planner_ms");
  report.planner_iterations = r.Int("planner_iterations");
  report.planner_seconds = r.Double("planner_seconds");
  report.planner = r.String("planner");
  const json& messages = r.At("messages");
  if (!messages.is_object()) r.Fail("messages", "must be an object of counts");
  const Reader counts(messages, "report.messages.");
  for (const auto& [channel, count] : messages.items())
    report.messages[channel] = counts.Int(channel);
  report.state_gaps = r.Int("state_gaps");
  report.disturbances = DisturbancesFromJson(r);
  return report;
}

}  // namespace

Checkpoint CheckpointOf(const TaskManagerConfig& config) {
  const EpisodeConfig& e = config.episode;
  Checkpoint c;
  c.episode_id = config.episode_id;
  c.task = rewards::TaskKindName(e.task);
  c.protocol = ProtocolName(e.protocol.kind);
  c.reward_variant = rewards::RewardVariantName(e.reward_variant);
  c.seed = e.seed;
  c.physics_steps_per_reward = e.protocol.physics_steps_per_reward;
  c.num_rewards = e.protocol.num_rewards;
  c.walk_speed = e.walk_speed;
  c.walk_schedule = e.walk_schedule.empty() ? "" : FormatWalkSchedule(e.walk_schedule);
  return c;
}

json CheckpointToJson(const Checkpoint& c, size_t rewards_from, size_t planner_ms_from) {
  return {
      {"format", kFormat},
      {"rewards_from", rewards_from},
      {"planner_ms_from", planner_ms_from},
      {"episode_id", c.episode_id},
      {"task", c.task},
      {"protocol", c.protocol},
      {"reward_variant", c.reward_variant},
      {"seed", c.seed},
      {"physics_steps_per_reward", c.physics_steps_per_reward},
      {"num_rewards", c.num_rewards},
      {"walk_speed", Num(c.walk_speed)},
      {"walk_schedule", c.walk_schedule},
      {"episode", ProgressToJson(c.episode, rewards_from)},
      {"report", ReportToJson(c.report, planner_ms_from)},
      {"last_state_seq", c.last_state_seq},
      {"first_state_time", Num(c.first_state_time)},
      {"last_state_time", Num(c.last_state_time)},
      {"wall_seconds", Num(c.wall_seconds)},
  };
}

Checkpoint CheckpointFromJson(const json& j) {
  const Reader r(j, "");
  if (r.Int("format") != kFormat) {
    r.Fail("format", "is " + r.At("format").dump() + "; this task manager reads format " +
                         std::to_string(kFormat));
  }
  Checkpoint c;
  c.episode_id = r.Int("episode_id");
  c.task = r.String("task");
  c.protocol = r.String("protocol");
  c.reward_variant = r.String("reward_variant");
  c.seed = r.Unsigned("seed");
  c.physics_steps_per_reward = static_cast<int>(r.Int("physics_steps_per_reward"));
  c.num_rewards = r.Int("num_rewards");
  c.walk_speed = r.Double("walk_speed");
  c.walk_schedule = r.String("walk_schedule");
  c.episode = ProgressFromJson(r.Child("episode"));
  c.report = ReportFromJson(r.Child("report"));
  c.last_state_seq = r.Int("last_state_seq");
  c.first_state_time = r.Double("first_state_time");
  c.last_state_time = r.Double("last_state_time");
  c.wall_seconds = r.Double("wall_seconds");
  return c;
}

void CheckpointWriter::Append(const json& line) {
  out_ << line.dump() << '\n';
  out_.flush();
  if (!out_) {
    throw std::runtime_error("cannot write the checkpoint " + path_ + ": " + std::strerror(errno) +
                             " (give --checkpoint a path in a writable folder)");
  }
}

void CheckpointWriter::Rewrite(const Checkpoint& c) {
  if (out_.is_open()) out_.close();
  out_.clear();
  out_.open(path_, std::ios::trunc);
  Append(CheckpointToJson(c));
  rewards_ = c.episode.rewards.size();
  planner_ms_ = c.report.planner_ms.size();
}

void CheckpointWriter::Write(const Checkpoint& c) {
  // Arrays that did not grow from what the file holds (a new episode) need the file rewritten.
  if (!out_.is_open() || c.episode.rewards.size() < rewards_ ||
      c.report.planner_ms.size() < planner_ms_) {
    return Rewrite(c);
  }
  Append(CheckpointToJson(c, rewards_, planner_ms_));
  rewards_ = c.episode.rewards.size();
  planner_ms_ = c.report.planner_ms.size();
}

void WriteCheckpoint(const std::string& path, const Checkpoint& c) {
  CheckpointWriter(path).Rewrite(c);
}

std::optional<Checkpoint> ReadCheckpoint(const std::string& path) {
  if (!std::filesystem::exists(path)) return std::nullopt;
  const std::string fix = " (remove it to start the episode afresh)";
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the checkpoint " + path + fix);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  // getline also returns a last line without its newline: a write cut short, unless it is all
  // there is (a file written by other means).
  in.clear();
  in.seekg(-1, std::ios::end);
  const bool torn = !lines.empty() && in.get() != '\n';
  if (torn && lines.size() > 1) lines.pop_back();
  if (lines.empty()) throw std::runtime_error("checkpoint " + path + " is empty" + fix);

  Checkpoint joined;
  std::vector<double> rewards, planner_ms;
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::string where = "checkpoint " + path + " line " + std::to_string(i + 1) + ": ";
    try {
      const json j = json::parse(lines[i]);
      const Reader r(j, "");
      const auto check_from = [&](const char* key, size_t have) {
        const int64_t from = r.Int(key);
        if (from != static_cast<int64_t>(have)) {
          r.Fail(key, "is " + std::to_string(from) + ", but the lines before hold " +
                          std::to_string(have) + " entries");
        }
      };
      if (r.Int("format") == kFormat) {
        check_from("rewards_from", rewards.size());
        check_from("planner_ms_from", planner_ms.size());
      }
      joined = CheckpointFromJson(j);
      rewards.insert(rewards.end(), joined.episode.rewards.begin(), joined.episode.rewards.end());
      planner_ms.insert(planner_ms.end(), joined.report.planner_ms.begin(),
                        joined.report.planner_ms.end());
    } catch (const std::exception& e) {
      throw std::runtime_error(where + e.what() + fix);
    }
  }
  joined.episode.rewards = std::move(rewards);
  joined.report.planner_ms = std::move(planner_ms);
  return joined;
}

void CheckSameEpisode(const Checkpoint& saved, const TaskManagerConfig& config,
                      const std::string& path) {
  const Checkpoint now = CheckpointOf(config);
  std::ostringstream differs;
  auto compare = [&](const char* field, const auto& was, const auto& is) {
    if (was != is) differs << "\n  " << field << ": saved " << was << ", flags " << is;
  };
  compare("task", saved.task, now.task);
  compare("protocol", saved.protocol, now.protocol);
  compare("reward_variant", saved.reward_variant, now.reward_variant);
  compare("seed", saved.seed, now.seed);
  compare("physics_steps_per_reward", saved.physics_steps_per_reward, now.physics_steps_per_reward);
  compare("num_rewards (episode length)", saved.num_rewards, now.num_rewards);
  compare("walk_speed", saved.walk_speed, now.walk_speed);
  compare("walk_schedule", "'" + saved.walk_schedule + "'", "'" + now.walk_schedule + "'");
  if (differs.str().empty()) return;
  throw std::invalid_argument(
      "checkpoint " + path + " holds episode " + std::to_string(saved.episode_id) +
      ", but this task manager was started for another episode under the same id:" + differs.str() +
      "\nRestart it with the flags of the saved episode, give another --episode-id, or remove " +
      path + " to start afresh");
}

}  // namespace hbmpc::task_manager
