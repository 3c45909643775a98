#pragma once
// The task manager's checkpoint (--checkpoint FILE): what its episode has scored so far, so that a
// task manager killed mid-episode and started again with the same command line continues the same
// episode instead of resetting it. See server.h for when it is written and how a restart resumes.
//
// The file is JSON lines (format 2), appended to after every scored protocol step. The first line
// is the whole checkpoint; each later line is a whole checkpoint too, except that its growing
// arrays — episode.rewards and report.planner_ms — hold only what was added since the line before
// (rewards_from and planner_ms_from say at which index they start). So a write costs one step, not
// the episode so far (a 30-minute realtime episode has 90 000 steps). Reading replays the lines:
// the last line's fields, the arrays joined. A write cut short (SIGKILL, a crash) leaves a torn
// last line without its newline, which reading ignores: the line before is the checkpoint. It is
// not fsynced: it survives the process, not a power cut. Doubles are written so that they read
// back bit for bit (the shortest decimal that round-trips; "nan", "inf", "-inf" as strings, since
// JSON has no numbers for them).

#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "task_manager/config.h"
#include "task_manager/episode.h"
#include "task_manager/report.h"

namespace hbmpc::task_manager {

struct Checkpoint {
  // Which episode: a restart must be of the same one (CheckSameEpisode).
  int64_t episode_id = 0;
  std::string task, protocol, reward_variant;
  uint64_t seed = 0;
  int physics_steps_per_reward = 0;
  int64_t num_rewards = 0;
  double walk_speed = 0;
  std::string walk_schedule;  // FormatWalkSchedule; empty without one

  // Where it was.
  EpisodeProgress episode;
  TaskManagerReport report;      // planner statistics, message counts, state gaps so far
  int64_t last_state_seq = -1;   // the last state processed (a re-sent one is acknowledged)
  double first_state_time = -1;  // sim time of the first and last state of the episode (s)
  double last_state_time = -1;
  double wall_seconds = 0;  // episode wall time up to this checkpoint
};

// The identity fields of config's episode (the progress fields left at their defaults).
Checkpoint CheckpointOf(const TaskManagerConfig& config);

// One line of the file: c with its growing arrays from these indices on (0, 0: the whole of it).
nlohmann::json CheckpointToJson(const Checkpoint& c, size_t rewards_from = 0,
                                size_t planner_ms_from = 0);
// One line as it is (its arrays are what that line holds). Throws std::invalid_argument naming the
// missing or malformed field.
Checkpoint CheckpointFromJson(const nlohmann::json& j);

// Writes a checkpoint file: the first Write (and Rewrite) writes the whole checkpoint, replacing
// the file; each later Write appends what changed. Throws std::runtime_error naming the file and
// the system's reason.
class CheckpointWriter {
 public:
  explicit CheckpointWriter(std::string path) : path_(std::move(path)) {}
  void Write(const Checkpoint& c);
  // Replaces the file with c whole (a resumed task manager: drops a torn last line, if any).
  void Rewrite(const Checkpoint& c);
  const std::string& path() const { return path_; }

 private:
  void Append(const nlohmann::json& line);

  std::string path_;
  std::ofstream out_;
  size_t rewards_ = 0, planner_ms_ = 0;  // entries already in the file
};

// A file holding c whole.
void WriteCheckpoint(const std::string& path, const Checkpoint& c);
// std::nullopt when FILE does not exist; throws std::runtime_error naming the file, the line and
// the field when it cannot be read, with the fix (remove it to start afresh).
std::optional<Checkpoint> ReadCheckpoint(const std::string& path);

// Throws std::invalid_argument naming every field in which the saved episode differs from config's
// (same episode id, another task, protocol, seed...), and what to do.
void CheckSameEpisode(const Checkpoint& saved, const TaskManagerConfig& config,
                      const std::string& path);

}  // namespace hbmpc::task_manager
