#include "logger/export_csv.h"

#include <filesystem>
#include <fstream>
#include <stdexcept>

namespace hbmpc::logger {
namespace {

using Row = CsvTable::Row;

void Fill(Row* r, const hbmpc_msgs::robot_state_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("publish_wall_utime", m.publish_wall_utime);
  r->Set("episode_id", m.episode_id);
  r->Set("physics_step", m.physics_step);
  r->Set("time", m.time);
  r->Set("awaiting_plan", int64_t{m.awaiting_plan});
  r->Set("control_source", int64_t{m.control_source});
  r->Set("applied_plan_seq", m.applied_plan_seq);
  r->Set("diverged", int64_t{m.diverged});
  r->SetArray("qpos", m.qpos.data(), m.qpos.size());
  r->SetArray("qvel", m.qvel.data(), m.qvel.size());
  r->SetArray("act", m.act.data(), m.act.size());
  r->SetArray("ctrl", m.ctrl.data(), m.ctrl.size());
  for (size_t i = 0; i < m.mocap_pos.size(); ++i) {
    r->SetArray("mocap_pos_" + std::to_string(i), m.mocap_pos[i].data(), 3);
    r->SetArray("mocap_quat_" + std::to_string(i), m.mocap_quat[i].data(), 4);
  }
  r->SetArray("sensordata", m.sensordata.data(), m.sensordata.size());
}

void Fill(Row* r, const hbmpc_msgs::plan_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("answers_state_seq", m.answers_state_seq);
  r->Set("episode_id", m.episode_id);
  r->Set("planner", m.planner);
  r->Set("interpolation", int64_t{m.interpolation});
  r->Set("num_knots", int64_t{m.num_knots});
  r->Set("nu", int64_t{m.nu});
  r->Set("num_feedback_knots", int64_t{m.num_feedback_knots});
  r->Set("num_gain_knots", int64_t{m.num_gain_knots});
  r->SetArray("knot_time", m.knot_times.data(), m.knot_times.size());
  for (size_t k = 0; k < m.actions.size(); ++k) {
    r->SetArray("action_" + std::to_string(k), m.actions[k].data(), m.actions[k].size());
  }
}

void Fill(Row* r, const hbmpc_msgs::episode_status_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("episode_id", m.episode_id);
  r->Set("state_seq", m.state_seq);
  r->Set("phase", int64_t{m.phase});
  r->Set("ended_by", int64_t{m.ended_by});
  r->Set("env_step", m.env_step);
  r->Set("reward", m.reward);
  r->Set("score", m.score);
  for (int i = 0; i < m.num_factors; ++i) r->Set("factor_" + m.factor_names[i], m.factor_values[i]);
  r->SetArray("target", m.target, 3);
  r->Set("targets_reached", int64_t{m.targets_reached});
  r->Set("walk_speed", m.walk_speed);
  r->Set("walk_direction", m.walk_direction);
  r->Set("fell", int64_t{m.fell});
  r->Set("fall_time", m.fall_time);
  r->Set("reason", m.reason);
}

void Fill(Row* r, const hbmpc_msgs::planner_status_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("answers_state_seq", m.answers_state_seq);
  r->Set("plan_seq", m.plan_seq);
  r->Set("planner", m.planner);
  r->Set("threads", int64_t{m.threads});
  r->Set("iterations", int64_t{m.iterations});
  r->Set("iteration_ms", m.iteration_ms);
  r->Set("derivatives_ms", m.derivatives_ms);
  r->Set("backward_pass_ms", m.backward_pass_ms);
  r->Set("rollouts_ms", m.rollouts_ms);
  r->Set("total_return", m.total_return);
  r->Set("regularization", m.regularization);
  r->Set("step_size", m.step_size);
  r->Set("diverged_rollouts", int64_t{m.diverged_rollouts});
  r->Set("state_prediction_ms", m.state_prediction_ms);
  for (int i = 0; i < m.num_goals; ++i) r->Set(m.goal_names[i], m.goal_values[i]);
}

void Fill(Row* r, const hbmpc_msgs::episode_command_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("episode_id", m.episode_id);
  r->Set("command", int64_t{m.command});
  r->Set("task", m.task);
  r->Set("cost", m.cost);
  r->Set("keyframe", m.keyframe);
  r->Set("seed", m.seed);
  r->Set("reset_noise", m.reset_noise);
  r->SetArray("target", m.target, 3);
  r->Set("walk_speed", m.walk_speed);
  r->Set("walk_direction", m.walk_direction);
  for (int i = 0; i < m.num_params; ++i) r->Set("param_" + m.param_names[i], m.param_values[i]);
}

void Fill(Row* r, const hbmpc_msgs::heartbeat_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("process", m.process);
  r->Set("pid", int64_t{m.pid});
  r->Set("state", int64_t{m.state});
  r->Set("detail", m.detail);
  for (int i = 0; i < m.num_counters; ++i)
    r->Set("counter_" + m.counter_names[i], m.counter_values[i]);
}

void Fill(Row* r, const hbmpc_msgs::run_metadata_t& m) {
  r->Set("utime", m.utime);
  r->Set("run_id", m.run_id);
  r->Set("git_commit", m.git_commit);
  r->Set("git_dirty", int64_t{m.git_dirty});
  r->Set("host", m.host);
  r->Set("hbmpc_version", m.hbmpc_version);
  r->Set("mujoco_version", m.mujoco_version);
  for (size_t i = 0; i < m.seeds.size(); ++i) r->Set("seed_" + std::to_string(i), m.seeds[i]);
  r->Set("config_yaml", m.config_yaml);
}

void Fill(Row* r, const hbmpc_msgs::disturbance_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("episode_id", m.episode_id);
  r->Set("physics_step", m.physics_step);
  r->Set("kind", int64_t{m.kind});
  r->Set("source", m.source);
  r->Set("source_index", int64_t{m.source_index});
  r->Set("body", m.body);
  r->Set("start_time", m.start_time);
  r->Set("duration", m.duration);
  r->SetArray("force", m.force, 3);
  r->SetArray("delta_v", m.delta_v, 3);
  r->Set("impulse", m.impulse);
}

void Fill(Row* r, const hbmpc_msgs::robot_sensors_t& m) {
  r->Set("utime", m.utime);
  r->Set("seq", m.seq);
  r->Set("publish_wall_utime", m.publish_wall_utime);
  r->Set("episode_id", m.episode_id);
  r->Set("physics_step", m.physics_step);
  r->Set("state_seq", m.state_seq);
  r->Set("awaiting_plan", int64_t{m.awaiting_plan});
  r->SetArray("joint_pos", m.joint_pos.data(), m.joint_pos.size());
  r->SetArray("joint_vel", m.joint_vel.data(), m.joint_vel.size());
  r->SetArray("gyro", m.gyro, 3);
  r->SetArray("accelerometer", m.accelerometer, 3);
  r->Set("has_orientation", int64_t{m.has_orientation});
  r->SetArray("orientation", m.orientation, 4);
  r->SetArray("ctrl", m.ctrl.data(), m.ctrl.size());
  r->SetArray("object_qpos", m.object_qpos.data(), m.object_qpos.size());
  r->SetArray("object_qvel", m.object_qvel.data(), m.object_qvel.size());
  for (size_t i = 0; i < m.mocap_pos.size(); ++i) {
    r->SetArray("mocap_pos_" + std::to_string(i), m.mocap_pos[i].data(), 3);
    r->SetArray("mocap_quat_" + std::to_string(i), m.mocap_quat[i].data(), 4);
  }
  r->Set("noise", int64_t{m.noise});
}

// Channel names become file names: keep them to a safe alphabet.
std::string FileName(const std::string& channel) {
  std::string out;
  for (char c : channel)
    out += (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-') ? c : '_';
  return out + ".csv";
}

}  // namespace

std::map<std::string, CsvTable> ExportTables(const DecodedLog& log) {
  std::map<std::string, CsvTable> tables;
  for (const auto& e : log.events) {
    if (std::holds_alternative<std::monostate>(e.message)) continue;
    Row row;
    row.Set("log_timestamp", e.timestamp);
    std::visit(
        [&](const auto& m) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(m)>, std::monostate>) Fill(&row, m);
        },
        e.message);
    tables[e.channel].Add(row);
  }
  return tables;
}

std::map<std::string, size_t> WriteCsvFiles(const std::map<std::string, CsvTable>& tables,
                                            const std::string& out_dir) {
  std::filesystem::create_directories(out_dir);
  std::map<std::string, size_t> written;
  for (const auto& [channel, table] : tables) {
    const std::string path = (std::filesystem::path(out_dir) / FileName(channel)).string();
    std::ofstream out(path);
    if (!out) throw std::runtime_error("cannot write " + path);
    table.Write(out);
    written[path] = table.rows();
  }
  return written;
}

}  // namespace hbmpc::logger
