#include "logger/report.h"

#include <cmath>
#include <optional>

#include "disturbances/message.h"
#include "logger/estimation_error.h"
#include "logger/logged_scenario.h"
#include "model/fingerprint.h"
#include "model/model.h"
#include "rewards/factor_list.h"
#include "sensors/sensors.h"
#include "state/sensors_check.h"
#include "state/state_check.h"
#include "task_manager/config.h"
#include "task_manager/episode.h"
#include "task_manager/protocol.h"
#include "task_manager/report.h"
#include "task_manager/summary_json.h"

namespace hbmpc::logger {
namespace {

namespace tmgr = task_manager;
using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::episode_status_t;

}  // namespace

nlohmann::json ReportFromLog(const DecodedLog& log) {
  const hbmpc_msgs::run_metadata_t* metadata = log.metadata();
  if (metadata == nullptr) throw ReportError("the log has no run_metadata_t (not a recorded run)");
  std::optional<scenario::Scenario> logged;
  try {
    logged = LoggedScenario(log);
  } catch (const std::exception& e) {
    throw ReportError(e.what());
  }
  if (!logged) {
    throw ReportError("the log's run_metadata_t has no configuration (config_yaml is empty)");
  }
  const scenario::Scenario& scenario = *logged;

  // The task manager's RESET is the episode's definition; its statuses name what it scored.
  const episode_command_t* reset = nullptr;
  const episode_status_t* first_status = nullptr;
  for (const auto& e : log.events) {
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (!reset && c->command == episode_command_t::RESET) reset = c;
    } else if (const auto* s = std::get_if<episode_status_t>(&e.message)) {
      if (!first_status) first_status = s;
    }
  }
  if (reset == nullptr) throw ReportError("the log has no RESET episode command");

  tmgr::TaskManagerConfig config;
  config.episode_id = reset->episode_id;
  config.keyframe = reset->keyframe;
  config.reset_noise = reset->reset_noise;
  config.cost = reset->cost;
  for (int i = 0; i < reset->num_params; ++i) {
    config.cost_parameters[reset->param_names[i]] = reset->param_values[i];
  }
  config.clock = scenario.clock;
  config.episode.seed = static_cast<uint64_t>(reset->seed);
  config.episode.walk_speed = reset->walk_speed;
  config.episode.walk_schedule = scenario.walk_schedule;
  const std::string task = first_status ? first_status->task : reset->task;
  const std::string protocol = first_status ? first_status->protocol : scenario.protocol;
  const std::string variant = first_status ? first_status->reward_variant : scenario.reward_variant;
  model::ModelPtr model;
  try {
    config.episode.task = rewards::ParseTaskKind(task);
    config.episode.reward_variant = rewards::ParseRewardVariant(variant);
    model = model::LoadModel(model::ResolveScene(scenario.scene.empty() ? task : scenario.scene));
    config.physics_timestep = model->opt.timestep;
    config.episode.protocol =
        tmgr::MakeProtocol(tmgr::ParseProtocol(protocol), config.episode.task, model->opt.timestep,
                           scenario.episode_seconds, scenario.physics_steps_per_reward);
  } catch (const ReportError&) {
    throw;
  } catch (const std::exception& e) {
    throw ReportError(std::string("cannot set up scoring from the log: ") + e.what());
  }
  if (first_status && first_status->num_env_steps != config.episode.protocol.num_rewards) {
    throw ReportError("the log's configuration gives " +
                      std::to_string(config.episode.protocol.num_rewards) +
                      " protocol steps but the task manager scored " +
                      std::to_string(first_status->num_env_steps));
  }

  // The task manager's loop, on the log's events instead of the bus.
  const int64_t fingerprint = model::InterfaceFingerprint(model.get());
  tmgr::Episode episode(model.get(), config.episode);
  tmgr::TaskManagerReport report;
  bool started = false;
  int64_t last_state_seq = -1;
  double first_state_time = -1, last_state_time = -1;
  const episode_status_t* last_status = nullptr;
  // Sensor messages of the episode: the physics steps missing between them are the messages the
  // noise model dropped (a drop takes no seq) and those lost on the way (seq gaps tell those).
  struct SensorTally {
    int64_t messages = 0, rejected = 0, steps_missing = 0, last_step = -1, last_seq = -1,
            seq_gaps = 0;
  } sensors_seen;
  std::optional<sensors::SensorLayout> sensor_layout;
  for (const auto& e : log.events) {
    if (const auto* ss = std::get_if<hbmpc_msgs::robot_sensors_t>(&e.message)) {
      if (ss->episode_id != config.episode_id) continue;
      if (!sensor_layout) {
        try {
          sensor_layout = sensors::MakeLayout(model.get());
        } catch (const std::exception& error) {
          throw ReportError(std::string("the log has sensor messages, but: ") + error.what());
        }
      }
      if (!state::CheckSensors(*ss, model.get(), *sensor_layout, fingerprint).ok()) {
        ++sensors_seen.rejected;
        continue;
      }
      if (ss->seq <= sensors_seen.last_seq) continue;  // a lockstep re-send, or out of order
      if (sensors_seen.last_seq >= 0) sensors_seen.seq_gaps += ss->seq - sensors_seen.last_seq - 1;
      sensors_seen.last_seq = ss->seq;
      ++sensors_seen.messages;
      // A state published again for the same step (the reset state) brings its reading again.
      if (ss->physics_step > sensors_seen.last_step) {
        if (sensors_seen.last_step >= 0) {
          sensors_seen.steps_missing += ss->physics_step - sensors_seen.last_step - 1;
        }
        sensors_seen.last_step = ss->physics_step;
      }
      continue;
    }
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->command == episode_command_t::START && c->episode_id == config.episode_id) {
        started = true;
      }
    } else if (const auto* s = std::get_if<episode_status_t>(&e.message)) {
      if (s->episode_id == config.episode_id) last_status = s;
    } else if (const auto* p = std::get_if<hbmpc_msgs::planner_status_t>(&e.message)) {
      if (!started || episode.ended()) continue;
      report.AddPlannerStatus(*p);
    } else if (const auto* d = std::get_if<hbmpc_msgs::disturbance_t>(&e.message)) {
      // As the task manager's OnDisturbance.
      if (d->episode_id != config.episode_id || !disturbances::CheckMessage(*d).empty()) continue;
      if (!started || episode.ended()) continue;
      report.AddDisturbance(*d);
    } else if (const auto* st = std::get_if<hbmpc_msgs::robot_state_t>(&e.message)) {
      if (st->episode_id != config.episode_id) continue;
      // As the task manager: the score is the sim's truth, never an estimate logged beside it.
      if (st->source != hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH) continue;
      if (!state::CheckState(*st, model.get(), fingerprint).ok()) continue;
      if (!started || episode.ended()) continue;
      if (st->seq <= last_state_seq) continue;  // a lockstep re-send, or out of order
      if (last_state_seq >= 0) report.state_gaps += st->seq - last_state_seq - 1;
      last_state_seq = st->seq;
      ++report.messages["state"];
      if (first_state_time < 0) first_state_time = st->time;
      last_state_time = st->time;
      if (st->diverged) {
        episode.End(tmgr::EndedBy::kDiverged, "the simulation diverged");
      } else {
        episode.OnState(st->physics_step, st->time, st->qpos, st->qvel, st->sensordata, st->ctrl);
      }
    }
  }
  if (last_state_seq < 0) throw ReportError("the log has no state of the episode it reset");
  // Ends decided outside the state stream (a signal, a silent sim) are only in the statuses.
  if (!episode.ended() && last_status && last_status->phase == episode_status_t::PHASE_ENDED) {
    episode.End(static_cast<tmgr::EndedBy>(last_status->ended_by), last_status->reason);
  }
  report.sim_seconds = last_state_time - first_state_time;

  nlohmann::json out = tmgr::SummaryToJson(config, episode, report, metadata->git_commit);
  for (const auto name : kNotRecomputable) out.erase(std::string(name));
  out["not_recomputable"] = kNotRecomputable;
  const rewards::FactorList factors = rewards::ListFactors(config.episode.task, episode.last());
  nlohmann::json last_factors = nlohmann::json::object();
  for (size_t i = 0; i < factors.names.size(); ++i)
    last_factors[factors.names[i]] = factors.values[i];
  out["last_factors"] = last_factors;
  out["state_source"] = scenario.state_source;  // as `hbmpc run` adds it, from the same scenario
  try {
    if (const auto error = EstimationErrorFromLog(log, model.get())) {
      out["estimation_error"] = ToJson(*error);
    }
  } catch (const std::invalid_argument& e) {
    throw ReportError(e.what());
  }
  nlohmann::json undecodable = nlohmann::json::object();
  for (const auto& [channel, u] : log.undecodable) undecodable[channel] = u.count;
  out["log"] = {{"events", log.events.size()},
                {"events_per_channel", log.per_channel},
                {"sequence_gaps", log.sequences.total_gaps()},
                {"streams", log.sequences.ToJson()},
                {"unknown", log.unknown},
                {"undecodable", undecodable},
                {"truncated_tail_bytes", log.file.truncated_tail_bytes}};
  if (sensors_seen.messages + sensors_seen.rejected > 0) {
    out["log"]["sensors"] = {{"messages", sensors_seen.messages},
                             {"physics_steps_missing", sensors_seen.steps_missing},
                             {"sequence_gaps", sensors_seen.seq_gaps},
                             {"rejected", sensors_seen.rejected}};
  }
  return out;
}

DecodedLog ConcatenateLogs(std::vector<DecodedLog> logs) {
  if (logs.empty()) throw ReportError("no log given");
  DecodedLog all;
  all.file = logs.front().file;
  all.file.truncated_tail_bytes = 0;
  for (size_t f = 0; f < logs.size(); ++f) {
    DecodedLog& log = logs[f];
    all.file.truncated_tail_bytes += log.file.truncated_tail_bytes;
    all.timestamps_backwards += log.timestamps_backwards;
    all.eventnum_gaps += log.eventnum_gaps;
    for (const auto& [channel, count] : log.unknown) all.unknown[channel] += count;
    for (const auto& [channel, u] : log.undecodable) {
      Undecodable& into = all.undecodable[channel];
      if (into.count == 0) into.first_reason = u.first_reason;
      into.count += u.count;
    }
    for (DecodedEvent& e : log.events) {
      const bool later_metadata =
          f > 0 && std::holds_alternative<hbmpc_msgs::run_metadata_t>(e.message);
      if (later_metadata) continue;
      ++all.per_channel[e.channel];
      if (!std::holds_alternative<std::monostate>(e.message)) {
        const SequenceKey key = SequenceOf(e.channel, e.message);
        all.sequences.Add(key.stream, key.seq);
      }
      all.events.push_back(std::move(e));
    }
  }
  return all;
}

nlohmann::json ReportFromLogs(std::vector<DecodedLog> logs) {
  nlohmann::json files = nlohmann::json::array();
  for (const DecodedLog& log : logs) {
    files.push_back(
        {{"events", log.events.size()}, {"truncated_tail_bytes", log.file.truncated_tail_bytes}});
  }
  nlohmann::json out = ReportFromLog(ConcatenateLogs(std::move(logs)));
  out["log"]["files"] = files;
  return out;
}

}  // namespace hbmpc::logger
