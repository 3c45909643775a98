// The task manager's checkpoint: an episode saved mid-way (through the file format) and restored
// goes on to bit-identical results, and a checkpoint of another episode is refused by name.

#include "task_manager/checkpoint.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "model/model.h"
#include "model/reset.h"
#include "task_manager/episode.h"
#include "task_manager/protocol.h"
#include "task_manager/walk_schedule.h"

namespace hbmpc::task_manager {
namespace {

using rewards::TaskKind;

// One state of a recorded trajectory, as the sim would publish it.
struct State {
  int64_t physics_step;
  double time;
  std::vector<double> qpos, qvel, sensordata, ctrl;
};

// A trajectory of the scene's robot under wobbling controls (so every reward differs), a state
// every `cadence` physics steps. At the protocol steps in `box_on_target` (Push) the box is put on
// target draw n (the n-th entry) and the sensors recomputed, so that targets are reached and
// re-spawned along the way. base_vy > 0 sets the robot moving along world y at each state (so
// that Walk's move factor tells the goals apart).
std::vector<State> Trajectory(const std::string& scene, int steps, int cadence,
                              const std::vector<int>& box_on_target = {}, uint64_t seed = 0,
                              double base_vy = 0) {
  model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
  model::DataPtr d = model::MakeData(m.get());
  model::ResetToKeyframe(m.get(), d.get(), "home", 3, 0.01);
  mj_forward(m.get(), d.get());
  std::vector<State> states;
  for (int k = 1; k <= steps; ++k) {
    for (int i = 0; i < cadence; ++i) {
      for (int u = 0; u < m->nu; ++u) {
        d->ctrl[u] = 0.2 * std::sin(0.05 * (k * cadence + i) + u);
      }
      mj_step(m.get(), d.get());
    }
    for (size_t n = 0; n < box_on_target.size(); ++n) {
      if (box_on_target[n] != k) continue;
      const int box = m->jnt_qposadr[model::RequireId(m.get(), mjOBJ_JOINT, "box_free")];
      const auto target = DrawPushTarget(seed, static_cast<int64_t>(n));
      std::copy(target.begin(), target.end(), d->qpos + box);
      mj_forward(m.get(), d.get());
    }
    if (base_vy > 0) {
      d->qvel[1] = base_vy;
      mj_forward(m.get(), d.get());
    }
    states.push_back({k * cadence,
                      d->time,
                      {d->qpos, d->qpos + m->nq},
                      {d->qvel, d->qvel + m->nv},
                      {d->sensordata, d->sensordata + m->nsensordata},
                      {d->ctrl, d->ctrl + m->nu}});
  }
  return states;
}

Episode::Update Feed(Episode* e, const State& s) {
  return e->OnState(s.physics_step, s.time, s.qpos, s.qvel, s.sensordata, s.ctrl);
}

// Bit-for-bit equality of doubles (NaN equal to NaN of the same bits).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

void ExpectSameEpisode(const Episode& a, const Episode& b) {
  const EpisodeProgress &p = a.progress(), &q = b.progress();
  ASSERT_EQ(p.rewards.size(), q.rewards.size());
  for (size_t i = 0; i < p.rewards.size(); ++i) {
    EXPECT_TRUE(SameBits(p.rewards[i], q.rewards[i])) << "reward " << i;
  }
  EXPECT_TRUE(SameBits(p.score, q.score)) << p.score << " vs " << q.score;
  EXPECT_TRUE(SameBits(p.squared_velocity_sum, q.squared_velocity_sum));
  EXPECT_TRUE(SameBits(p.min_pelvis_height, q.min_pelvis_height));
  EXPECT_TRUE(SameBits(p.fall_time, q.fall_time));
  EXPECT_TRUE(SameBits(p.last.reward, q.last.reward));
  for (size_t f = 0; f < p.last.factors.size(); ++f) {
    EXPECT_TRUE(SameBits(p.last.factors[f], q.last.factors[f])) << "factor " << f;
  }
  EXPECT_EQ(p.env_step, q.env_step);
  EXPECT_EQ(p.missed, q.missed);
  EXPECT_EQ(p.target_draws, q.target_draws);
  EXPECT_EQ(p.walk_goal_index, q.walk_goal_index);
  EXPECT_EQ(p.targets_reached, q.targets_reached);
  EXPECT_EQ(p.ended_by, q.ended_by);
  EXPECT_EQ(p.reason, q.reason);
  for (int i = 0; i < 3; ++i) EXPECT_TRUE(SameBits(a.target()[i], b.target()[i]));
  EXPECT_EQ(a.walk_goal().speed, b.walk_goal().speed);
}

TaskManagerConfig Config(TaskKind task, ProtocolKind protocol, double seconds) {
  TaskManagerConfig c;
  c.episode.task = task;
  c.episode.protocol = MakeProtocol(protocol, task, 0.002, seconds);
  c.episode.seed = 11;
  c.episode_id = 4;
  return c;
}

std::string TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("hbmpc_checkpoint_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Runs `config` over the trajectory twice: straight through, and stopped after `stop_after`
// states, saved to a file, read back into a fresh Episode and continued; both must agree bit for
// bit. Returns the straight one.
Episode ExpectStopAndGoIsExact(const std::string& scene, const TaskManagerConfig& config,
                               const std::vector<State>& states, size_t stop_after) {
  model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
  Episode straight(m.get(), config.episode);
  Episode first(m.get(), config.episode);
  for (size_t i = 0; i < stop_after; ++i) {
    Feed(&straight, states[i]);
    Feed(&first, states[i]);
  }
  Checkpoint saved = CheckpointOf(config);
  saved.episode = first.progress();
  saved.last_state_seq = 1234;
  saved.report.planner_ms = {33.25, std::nan("")};
  saved.report.messages["state"] = static_cast<int64_t>(stop_after);
  const std::string path = TempPath(scene + ".json");
  WriteCheckpoint(path, saved);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const std::optional<Checkpoint> read = ReadCheckpoint(path);
  if (!read) ADD_FAILURE() << "the checkpoint was not read back";
  if (!read) return straight;
  EXPECT_EQ(read->last_state_seq, 1234);
  EXPECT_EQ(read->report.planner_ms[0], 33.25);
  EXPECT_TRUE(std::isnan(read->report.planner_ms[1]));
  EXPECT_EQ(read->report.messages.at("state"), static_cast<int64_t>(stop_after));
  EXPECT_NO_THROW(CheckSameEpisode(*read, config, path));

  Episode resumed(m.get(), config.episode);
  resumed.Restore(read->episode);
  ExpectSameEpisode(first, resumed);
  for (size_t i = stop_after; i < states.size(); ++i) {
    const Episode::Update a = Feed(&straight, states[i]);
    const Episode::Update b = Feed(&resumed, states[i]);
    EXPECT_EQ(a.scored, b.scored) << i;
    EXPECT_EQ(a.respawned_target, b.respawned_target) << i;
    EXPECT_EQ(a.new_walk_goal.has_value(), b.new_walk_goal.has_value()) << i;
  }
  ExpectSameEpisode(straight, resumed);
  EXPECT_GT(straight.env_step(), static_cast<int64_t>(stop_after));
  return straight;
}

TEST(Checkpoint, AStandEpisodeSavedMidWayAndRestoredGoesOnBitForBit) {
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kHumanoidBench, 2.0);
  // The wobbling robot falls after the stop (at 1.56 s): the fall is found and ends the episode
  // the same way in both.
  const Episode e = ExpectStopAndGoIsExact("stand", config, Trajectory("stand", 100, 10), 37);
  EXPECT_EQ(e.ended_by(), EndedBy::kFell);
  EXPECT_GT(e.fall_time(), 37 * 0.02);
  EXPECT_GT(e.smoothness(), 0);
}

TEST(Checkpoint, AWalkScheduleResumesWithTheGoalInForce) {
  TaskManagerConfig config = Config(TaskKind::kWalk, ProtocolKind::kExtended, 1.0);
  config.episode.walk_schedule = ParseWalkSchedule("0:1:0,0.3:0.5:90,0.61:0.8:0");
  // Stopped inside the second goal: the restored episode must score against it, and go on to
  // the third.
  const Episode e =
      ExpectStopAndGoIsExact("walk", config, Trajectory("walk", 50, 10, {}, 0, 0.5), 20);
  EXPECT_EQ(e.walk_goal().speed, 0.8);
  EXPECT_GT(e.env_step(), 30);  // still up past the third goal's start
  // Moving along y at the second goal's speed and direction: its steps score more than the first
  // goal's (so a restored episode scoring against a stale goal would show).
  EXPECT_GT(e.rewards()[20], e.rewards()[5] + 0.1);
}

TEST(Checkpoint, PushResumesWithTheTargetsDrawnAndReached) {
  const TaskManagerConfig config = Config(TaskKind::kPush, ProtocolKind::kExtended, 1.0);
  // Targets reached at protocol steps 5, 12 (before the stop) and 30 (after it).
  const Episode e = ExpectStopAndGoIsExact(
      "push", config, Trajectory("push", 50, 10, {5, 12, 30}, config.episode.seed), 20);
  EXPECT_EQ(e.targets_reached(), 3);
  EXPECT_EQ(e.target(), DrawPushTarget(config.episode.seed, 3));
}

TEST(Checkpoint, RestoreRefusesProgressThatCannotBelongToTheConfig) {
  model::ModelPtr m = model::LoadModel(model::ResolveScene("stand"));
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kHumanoidBench, 2.0);
  Episode e(m.get(), config.episode);
  EpisodeProgress p;
  p.env_step = 101;  // the episode has 100 steps
  p.rewards.assign(101, 1.0);
  EXPECT_THROW(e.Restore(p), std::invalid_argument);
  p.env_step = 10;
  p.rewards.assign(9, 1.0);  // one short, and none missed
  EXPECT_THROW(e.Restore(p), std::invalid_argument);
  p.rewards.assign(10, 1.0);
  p.walk_goal_index = 1;  // Stand has the one default goal
  EXPECT_THROW(e.Restore(p), std::invalid_argument);
  p.walk_goal_index = 0;
  EXPECT_NO_THROW(e.Restore(p));
  EXPECT_EQ(e.env_step(), 10);
}

TEST(Checkpoint, AnotherEpisodeUnderTheSameIdIsRefusedNamingTheFields) {
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kHumanoidBench, 2.0);
  Checkpoint saved = CheckpointOf(config);
  TaskManagerConfig other = config;
  other.episode.seed = 12;
  try {
    CheckSameEpisode(saved, other, "/x/checkpoint.json");
    FAIL() << "a different seed was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("seed: saved 11, flags 12"), std::string::npos) << what;
    EXPECT_NE(what.find("remove /x/checkpoint.json"), std::string::npos) << what;
    EXPECT_EQ(what.find("task:"), std::string::npos) << what;
  }
  other = config;
  other.episode.protocol = MakeProtocol(ProtocolKind::kHumanoidBench, TaskKind::kStand, 0.002, 4.0);
  EXPECT_THROW(CheckSameEpisode(saved, other, "f"), std::invalid_argument);
}

std::vector<std::string> Lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

// A checkpoint after `steps` scored steps (rewards k/10) and as many planner statuses.
Checkpoint After(const TaskManagerConfig& config, int steps) {
  Checkpoint c = CheckpointOf(config);
  for (int k = 0; k < steps; ++k) {
    c.episode.rewards.push_back(0.1 * k);
    c.report.planner_ms.push_back(30.0 + k);
  }
  c.episode.env_step = steps;
  c.episode.score = 0.05 * steps * (steps - 1);
  c.last_state_seq = 10 * steps;
  return c;
}

TEST(Checkpoint, EachWriteAppendsOnlyWhatGrewAndReadingJoinsTheLines) {
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kExtended, 100.0);
  const std::string path = TempPath("journal.json");
  CheckpointWriter writer(path);
  for (int steps = 1; steps <= 2000; ++steps) writer.Write(After(config, steps));
  const std::vector<std::string> lines = Lines(path);
  ASSERT_EQ(lines.size(), 2000u);
  // A write costs one step however long the episode: the last line is about as long as the tenth
  // (longer numbers only), and a small part of the checkpoint written whole.
  EXPECT_LT(lines.back().size(), lines[9].size() * 11 / 10);
  EXPECT_LT(10 * lines.back().size(), CheckpointToJson(After(config, 2000)).dump().size());
  const nlohmann::json last = nlohmann::json::parse(lines.back());
  EXPECT_EQ(last["rewards_from"], 1999);
  EXPECT_EQ(last["episode"]["rewards"].size(), 1u);

  const std::optional<Checkpoint> read = ReadCheckpoint(path);
  ASSERT_TRUE(read.has_value());
  const Checkpoint expected = After(config, 2000);
  EXPECT_EQ(read->episode.rewards, expected.episode.rewards);
  EXPECT_EQ(read->report.planner_ms, expected.report.planner_ms);
  EXPECT_EQ(read->episode.env_step, 2000);
  EXPECT_EQ(read->last_state_seq, 20000);
  EXPECT_TRUE(SameBits(read->episode.score, expected.episode.score));

  // A new episode's (shorter) arrays start the file afresh.
  writer.Write(After(config, 3));
  EXPECT_EQ(Lines(path).size(), 1u);
  EXPECT_EQ(ReadCheckpoint(path)->episode.rewards.size(), 3u);
}

TEST(Checkpoint, AWriteCutShortIsIgnoredAndTheResumedWriterDropsIt) {
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kExtended, 100.0);
  const std::string path = TempPath("torn.json");
  {
    CheckpointWriter writer(path);
    for (int steps = 1; steps <= 5; ++steps) writer.Write(After(config, steps));
  }
  // Killed in the middle of the sixth write.
  const std::string sixth = CheckpointToJson(After(config, 6), 5, 5).dump();
  std::ofstream(path, std::ios::app) << sixth.substr(0, sixth.size() / 2);
  std::optional<Checkpoint> read = ReadCheckpoint(path);
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->episode.env_step, 5);
  EXPECT_EQ(read->episode.rewards.size(), 5u);

  // The restarted task manager continues the file from what it read.
  CheckpointWriter resumed(path);
  resumed.Rewrite(*read);
  resumed.Write(After(config, 6));
  resumed.Write(After(config, 7));
  for (const std::string& line : Lines(path)) EXPECT_TRUE(nlohmann::json::accept(line)) << line;
  read = ReadCheckpoint(path);
  EXPECT_EQ(read->episode.rewards, After(config, 7).episode.rewards);
}

TEST(Checkpoint, ALineThatDoesNotContinueTheOneBeforeIsRefusedNamingIt) {
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kExtended, 100.0);
  const std::string path = TempPath("gap.json");
  std::ofstream(path) << CheckpointToJson(After(config, 3)).dump() << "\n"
                      << CheckpointToJson(After(config, 6), 4, 3).dump() << "\n";
  try {
    ReadCheckpoint(path);
    FAIL() << "a line skipping a reward was read";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
    EXPECT_NE(what.find("'rewards_from' is 4, but the lines before hold 3"), std::string::npos)
        << what;
    EXPECT_NE(what.find("remove it"), std::string::npos) << what;
  }
}

TEST(Checkpoint, AMissingFileIsNoCheckpointAndABrokenOneNamesTheField) {
  EXPECT_FALSE(ReadCheckpoint(TempPath("none.json")).has_value());
  const TaskManagerConfig config = Config(TaskKind::kStand, ProtocolKind::kHumanoidBench, 2.0);
  nlohmann::json j = CheckpointToJson(CheckpointOf(config));
  j["episode"].erase("score");
  const std::string path = TempPath("broken.json");
  std::ofstream(path) << j.dump();
  try {
    ReadCheckpoint(path);
    FAIL() << "a checkpoint without a score was read";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'episode.score' is missing"), std::string::npos)
        << e.what();
  }
  std::ofstream(path) << "{\"format\": 1, \"episode_id\"";  // cut short
  EXPECT_THROW(ReadCheckpoint(path), std::runtime_error);
}

}  // namespace
}  // namespace hbmpc::task_manager
