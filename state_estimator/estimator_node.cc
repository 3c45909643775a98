#include "state_estimator/estimator_node.h"

#include <cmath>

#include "model/fingerprint.h"
#include "state/sensors_check.h"
#include "state_estimator/sensors_message.h"

namespace hbmpc::state_estimator {
namespace {

// The pelvis's x, y and yaw in a qpos (free joint at base_qpos).
BaseGuess GuessFrom(const double* qpos, int base_qpos) {
  const double* q = qpos + base_qpos + 3;  // w x y z
  return {qpos[base_qpos], qpos[base_qpos + 1],
          std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]))};
}

}  // namespace

EstimatorNode::EstimatorNode(const mjModel* m, const NodeConfig& config, bus::Counters* counters)
    : m_(m),
      config_(config),
      counters_(counters),
      fingerprint_(model::InterfaceFingerprint(m)),
      estimator_(m, config.estimator),
      sensor_layout_(sensors::MakeLayout(m)),
      d_(model::MakeData(m)) {
  const int key = mj_name2id(m, mjOBJ_KEY, config.keyframe.c_str());
  const double* qpos = key >= 0 ? m->key_qpos + key * m->nq : m->qpos0;
  keyframe_guess_ = GuessFrom(qpos, estimator_.layout().base_qpos);
  for (const char* why :
       {"sensors_rejected_wrong_model", "sensors_rejected_wrong_size",
        "sensors_rejected_non_finite", "sensors_rejected_bad_value", "sensors_rejected_stale",
        "estimator_reinitialised", "estimates_published"}) {
    counters_->Increment(why, 0);  // listed from the first heartbeat on
  }
}

void EstimatorNode::Reinitialise(const std::string& why, const BaseGuess& guess,
                                 int64_t physics_step) {
  estimator_.Initialize(reading_, guess);
  initialized_ = true;
  trusted_from_step_ = physics_step == 0 ? 0 : physics_step + config_.warmup_steps;
  last_reinit_ = why;
  counters_->Increment("estimator_reinitialised");
  counters_->Increment("estimator_reinitialised_" + why);
}

hbmpc_msgs::robot_state_t* EstimatorNode::Process(const hbmpc_msgs::robot_sensors_t& msg) {
  const state::SensorsCheck check = state::CheckSensors(msg, m_, sensor_layout_, fingerprint_);
  if (!check.ok()) {
    last_rejection_ = std::string("sensors_rejected_") + state::RejectionName(check.rejection);
    last_rejection_detail_ = check.detail;
    counters_->Increment(last_rejection_);
    return nullptr;
  }
  const bool same_episode = initialized_ && msg.episode_id == episode_id_;
  // An earlier step (a late arrival) says nothing new.
  if (same_episode && msg.physics_step < physics_step_) {
    last_rejection_ = "sensors_rejected_stale";
    last_rejection_detail_ = "physics_step " + std::to_string(msg.physics_step) + " is before " +
                             std::to_string(physics_step_);
    counters_->Increment(last_rejection_);
    return nullptr;
  }
  // The same step again: the sim republishes the state it waits on (after a reset, and each
  // heartbeat period until a plan answers it), and the sensors with it. The filter has seen the
  // step; the estimate goes out again under this message's state seq and handshake.
  if (same_episode && msg.physics_step == physics_step_) {
    counters_->Increment("sensors_repeated");
    if (msg.state_seq < 0) return nullptr;
    if (!published_step_) FillState(msg);
    state_.seq = msg.state_seq;
    state_.awaiting_plan = msg.awaiting_plan;
    published_step_ = true;
    counters_->Increment("estimates_published");
    return &state_;
  }
  ToReading(msg, &reading_);
  if (!initialized_) {
    Reinitialise("start", keyframe_guess_, msg.physics_step);
  } else if (!same_episode) {
    Reinitialise("new_episode", keyframe_guess_, msg.physics_step);
  } else if (msg.physics_step - physics_step_ > config_.max_gap_steps) {
    // The same episode: where the robot was is a better guess for x, y and yaw than the keyframe.
    Reinitialise("gap", GuessFrom(estimator_.estimate().qpos.data(), estimator_.layout().base_qpos),
                 msg.physics_step);
  } else {
    estimator_.Update(reading_,
                      static_cast<double>(msg.physics_step - physics_step_) * m_->opt.timestep);
  }
  episode_id_ = msg.episode_id;
  physics_step_ = msg.physics_step;
  published_step_ = false;
  if (msg.state_seq < 0) return nullptr;
  FillState(msg);
  published_step_ = true;
  counters_->Increment("estimates_published");
  return &state_;
}

void EstimatorNode::FillState(const hbmpc_msgs::robot_sensors_t& msg) {
  const Estimate& e = estimator_.estimate();
  hbmpc_msgs::robot_state_t& s = state_;
  s.utime = msg.utime;
  s.seq = msg.state_seq;
  s.model_fingerprint = fingerprint_;
  s.episode_id = msg.episode_id;
  s.physics_step = msg.physics_step;
  // The sensors carry no mjData.time; utime is it rounded to the microsecond.
  s.time = static_cast<double>(msg.utime) * 1e-6;
  s.awaiting_plan = msg.awaiting_plan;
  s.source = hbmpc_msgs::robot_state_t::SOURCE_ESTIMATE;
  s.trusted = msg.physics_step >= trusted_from_step_;
  if (!s.trusted) counters_->Increment("estimates_untrusted");
  for (int i = 0; i < 3; ++i) {
    s.base_position_std[i] = e.position_std[i];
    s.base_orientation_std[i] = e.orientation_std[i];
    s.base_linear_velocity_std[i] = e.velocity_std[i];
  }
  // What drove the controls is the sim's to say; the sensors do not.
  s.control_source = hbmpc_msgs::robot_state_t::CONTROL_IDLE;
  s.applied_plan_seq = -1;
  s.diverged = false;
  s.nq = m_->nq;
  s.qpos.assign(e.qpos.begin(), e.qpos.end());
  s.nv = m_->nv;
  s.qvel.assign(e.qvel.begin(), e.qvel.end());
  s.na = m_->na;
  s.act.assign(m_->na, 0.0);
  s.nu = m_->nu;
  s.ctrl.assign(msg.ctrl.begin(), msg.ctrl.end());
  s.nmocap = msg.nmocap;
  s.mocap_pos = msg.mocap_pos;
  s.mocap_quat = msg.mocap_quat;
  // The planner's costs read sensordata: computed here at the estimate, under the controls of the
  // step that led to it (the sim's are of the state before that step).
  mju_copy(d_->qpos, e.qpos.data(), m_->nq);
  mju_copy(d_->qvel, e.qvel.data(), m_->nv);
  mju_copy(d_->ctrl, msg.ctrl.data(), m_->nu);
  for (int i = 0; i < m_->nmocap; ++i) {
    mju_copy(d_->mocap_pos + 3 * i, msg.mocap_pos[i].data(), 3);
    mju_copy(d_->mocap_quat + 4 * i, msg.mocap_quat[i].data(), 4);
  }
  mj_forward(m_, d_.get());
  s.nsensordata = m_->nsensordata;
  s.sensordata.assign(d_->sensordata, d_->sensordata + m_->nsensordata);
}

}  // namespace hbmpc::state_estimator
