#include "tests/support/known_messages.h"

namespace hbmpc::wire::testing {
namespace {

// Steps are binary fractions so that Java and C++ compute bit-identical doubles.
std::vector<double> Ramp(int n, double first, double step) {
  std::vector<double> values(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) values[static_cast<size_t>(i)] = first + step * i;
  return values;
}

constexpr int64_t kModelFingerprint = 0x0123456789abcdefLL;

}  // namespace

hbmpc_msgs::robot_state_t KnownRobotState() {
  hbmpc_msgs::robot_state_t m{};
  m.utime = 1234567;
  m.seq = 42;
  m.publish_wall_utime = 1700000000123456LL;
  m.model_fingerprint = kModelFingerprint;
  m.episode_id = 7;
  m.physics_step = 617;
  m.time = 1.234567;
  m.awaiting_plan = 1;
  m.control_source = hbmpc_msgs::robot_state_t::CONTROL_PLAN;
  m.applied_plan_seq = 41;
  m.diverged = 0;
  m.source = hbmpc_msgs::robot_state_t::SOURCE_ESTIMATE;
  m.trusted = 1;
  for (int i = 0; i < 3; ++i) {
    m.base_position_std[i] = 0.0078125 * (i + 1);
    m.base_orientation_std[i] = 0.001953125 * (i + 1);
    m.base_linear_velocity_std[i] = 0.03125 * (i + 1);
  }
  m.nq = 26;
  m.qpos = Ramp(m.nq, -3.0, 0.5);
  m.nv = 25;
  m.qvel = Ramp(m.nv, -1.0, 0.125);
  m.na = 0;
  m.nu = 19;
  m.ctrl = Ramp(m.nu, -2.0, 0.25);
  m.nmocap = 1;
  m.mocap_pos = {{0.5, -0.25, 1.0}};
  m.mocap_quat = {{1.0, 0.0, 0.0, 0.0}};
  m.nsensordata = 78;
  m.sensordata = Ramp(m.nsensordata, 0.0, 0.0625);
  return m;
}

hbmpc_msgs::plan_t KnownPlan() {
  hbmpc_msgs::plan_t m{};
  m.utime = 20000;
  m.seq = 3;
  m.answers_state_seq = 41;
  m.model_fingerprint = kModelFingerprint;
  m.episode_id = 7;
  m.planner = "ilqg";
  m.interpolation = hbmpc_msgs::plan_t::INTERP_CUBIC;
  m.num_knots = 4;
  m.knot_times = Ramp(m.num_knots, 0.0, 0.015625);
  m.nu = 3;
  for (int k = 0; k < m.num_knots; ++k) m.actions.push_back(Ramp(m.nu, k, 0.5));
  m.num_feedback_knots = 2;
  m.nq = 3;
  m.nv = 2;
  m.na = 1;
  m.ndx = 2 * m.nv + m.na;
  m.num_gain_knots = m.num_feedback_knots;
  for (int k = 0; k < m.num_feedback_knots; ++k) {
    m.qpos_ref.push_back(Ramp(m.nq, 1.0 + k, 0.25));
    m.qvel_ref.push_back(Ramp(m.nv, -k, -0.125));
    m.act_ref.push_back(Ramp(m.na, 0.75 * k, 0.0));
    std::vector<std::vector<float>> gain(static_cast<size_t>(m.nu));
    for (int j = 0; j < m.nu; ++j) {
      for (int d = 0; d < m.ndx; ++d)
        gain[static_cast<size_t>(j)].push_back(0.5f * static_cast<float>(k * 100 + j * 10 + d));
    }
    m.gains.push_back(gain);
  }
  return m;
}

hbmpc_msgs::episode_command_t KnownEpisodeCommand() {
  hbmpc_msgs::episode_command_t m{};
  m.utime = 1700000000000001LL;
  m.seq = 5;
  m.episode_id = 8;
  m.command = hbmpc_msgs::episode_command_t::SET_TARGET;
  m.task = "push";
  m.cost = "hb";
  m.keyframe = "home";
  m.seed = 12345;
  m.reset_noise = 0.01;
  m.target[0] = 1.0;
  m.target[1] = -0.5;
  m.target[2] = 0.75;
  m.walk_speed = 1.0;
  m.walk_direction = 0.5;
  m.goal_time = 8.0;
  m.num_params = 2;
  m.param_names = {"weight.posture", "weight.height"};
  m.param_values = {0.25, 4.0};
  return m;
}

hbmpc_msgs::episode_status_t KnownEpisodeStatus() {
  hbmpc_msgs::episode_status_t m{};
  m.utime = 5000000;
  m.seq = 250;
  m.episode_id = 8;
  m.state_seq = 2500;
  m.phase = hbmpc_msgs::episode_status_t::PHASE_ENDED;
  m.ended_by = hbmpc_msgs::episode_status_t::ENDED_FELL;
  m.reason = "pelvis below 0.2 m";
  m.task = "stand";
  m.protocol = "lockstep";
  m.cost = "shaped";
  m.planner = "ilqg";
  m.reward_variant = "hb";
  m.env_step = 250;
  m.num_env_steps = 1000;
  m.reward = 0.875;
  m.score = 212.5;
  m.num_factors = 3;
  m.factor_names = {"standing", "upright", "small_control"};
  m.factor_values = {1.0, 0.5, 0.75};
  m.target[0] = 0.0;
  m.target[1] = 0.0;
  m.target[2] = 0.0;
  m.targets_reached = 0;
  m.walk_speed = 1.0;
  m.walk_direction = 0.5;
  m.fell = 1;
  m.fall_time = 4.98;
  return m;
}

hbmpc_msgs::planner_status_t KnownPlannerStatus() {
  hbmpc_msgs::planner_status_t m{};
  m.utime = 20000;
  m.seq = 3;
  m.answers_state_seq = 41;
  m.plan_seq = 3;
  m.planner = "sampling";
  m.threads = 8;
  m.iterations = 2;
  m.iteration_ms = 12.5;
  m.derivatives_ms = 6.25;
  m.backward_pass_ms = 1.5;
  m.rollouts_ms = 4.75;
  m.total_return = -3.125;
  m.regularization = 1e-6;
  m.step_size = 0.5;
  m.diverged_rollouts = 1;
  m.state_prediction_ms = 32.0;
  m.states_untrusted = 9;
  m.num_goals = 2;
  m.goal_names = {"goal.speed", "goal.direction"};
  m.goal_values = {0.6, 30.0};
  return m;
}

hbmpc_msgs::heartbeat_t KnownHeartbeat() {
  hbmpc_msgs::heartbeat_t m{};
  m.utime = 1700000000000002LL;
  m.seq = 99;
  m.process = "sim_server";
  m.pid = 4242;
  m.period_s = 0.5;
  m.state = hbmpc_msgs::heartbeat_t::DEGRADED;
  m.detail = "holding the last posture";
  m.model_fingerprint = kModelFingerprint;
  m.num_counters = 2;
  m.counter_names = {"plan_received", "plan_undecodable"};
  m.counter_values = {1000, -1};
  return m;
}

hbmpc_msgs::run_metadata_t KnownRunMetadata() {
  hbmpc_msgs::run_metadata_t m{};
  m.utime = 1700000000000003LL;
  m.seq = 0;
  m.run_id = "run-2024-01-01-000";
  m.git_commit = "0123456789abcdef0123456789abcdef01234567";
  m.git_dirty = 1;
  m.host = "localhost";
  m.hbmpc_version = "0.1.0";
  m.mujoco_version = "2.2.2";
  m.config_yaml = "task: stand\nseeds: [1, 2, 3]\n";
  m.num_seeds = 3;
  m.seeds = {1, 2, 3};
  return m;
}

hbmpc_msgs::disturbance_t KnownDisturbance() {
  hbmpc_msgs::disturbance_t m{};
  m.utime = 6000000;
  m.seq = 4;
  m.episode_id = 7;
  m.physics_step = 3000;
  m.kind = hbmpc_msgs::disturbance_t::PUSH;
  m.source = "random_pushes";
  m.source_index = 2;
  m.body = "pelvis";
  m.start_time = 6.0;
  m.duration = 0.1;
  m.force[0] = 120.0;
  m.force[1] = -160.0;
  m.force[2] = 0.0;
  m.impulse = 20.0;
  return m;
}

hbmpc_msgs::robot_sensors_t KnownRobotSensors() {
  hbmpc_msgs::robot_sensors_t m{};
  m.utime = 1234000;
  m.seq = 617;
  m.publish_wall_utime = 1700000000123456LL;
  m.model_fingerprint = kModelFingerprint;
  m.episode_id = 7;
  m.physics_step = 617;
  m.state_seq = 42;
  m.awaiting_plan = 1;
  m.num_joints = 19;
  m.joint_pos = Ramp(m.num_joints, -1.0, 0.125);
  m.joint_vel = Ramp(m.num_joints, 2.0, -0.25);
  m.gyro[0] = 0.5;
  m.gyro[1] = -0.25;
  m.gyro[2] = 0.125;
  m.accelerometer[0] = 0.0625;
  m.accelerometer[1] = -0.5;
  m.accelerometer[2] = 9.75;
  m.has_orientation = 1;
  m.orientation[0] = 0.5;
  m.orientation[1] = 0.5;
  m.orientation[2] = -0.5;
  m.orientation[3] = 0.5;
  m.nu = 19;
  m.ctrl = Ramp(m.nu, -2.0, 0.25);
  m.num_object_qpos = 7;
  m.object_qpos = Ramp(m.num_object_qpos, 0.5, 0.0625);
  m.num_object_qvel = 6;
  m.object_qvel = Ramp(m.num_object_qvel, -0.5, 0.03125);
  m.nmocap = 1;
  m.mocap_pos = {{0.5, -0.25, 1.0}};
  m.mocap_quat = {{1.0, 0.0, 0.0, 0.0}};
  m.noise = hbmpc_msgs::robot_sensors_t::NOISE_MODEL;
  return m;
}

}  // namespace hbmpc::wire::testing
