#pragma once
// The task manager's checkpoint (--checkpoint FILE): what its episode has scored so far, so that a
// task manager killed mid-episode and started again with the same command line continues the same
// episode instead of resetting it. See server.h for when it is written and how a restart resumes.
//
// The file is JSON, rewritten whole after every scored protocol step: first to FILE.tmp, then
// renamed over FILE, so a reader (a restarted task manager) sees the previous checkpoint or the new
// one, never half of one. It is not fsynced: it survives the process (SIGKILL, a crash), not a
// power cut. Doubles are written so that they read back bit for bit (the shortest decimal that
// round-trips; "nan", "inf", "-inf" as strings, since JSON has no numbers for them).

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "task_manager/episode.h"
#include "task_manager/server.h"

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

nlohmann::json CheckpointToJson(const Checkpoint& c);
// Throws std::invalid_argument naming the missing or malformed field.
Checkpoint CheckpointFromJson(const nlohmann::json& j);

// Writes FILE.tmp, then renames it over FILE. Throws std::runtime_error naming the file and the
// system's reason.
void WriteCheckpoint(const std::string& path, const Checkpoint& c);
// std::nullopt when FILE does not exist; throws std::runtime_error naming the file and the field
// when it cannot be read, with the fix (remove it to start afresh).
std::optional<Checkpoint> ReadCheckpoint(const std::string& path);

// Throws std::invalid_argument naming every field in which the saved episode differs from config's
// (same episode id, another task, protocol, seed...), and what to do.
void CheckSameEpisode(const Checkpoint& saved, const TaskManagerConfig& config,
                      const std::string& path);

}  // namespace hbmpc::task_manager
