#include "sim_server/simulation.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "model/fingerprint.h"
#include "model/reset.h"

namespace hbmpc::sim_server {
namespace {

bool AllFinite(const double* x, int n) {
  return std::all_of(x, x + n, [](double v) { return std::isfinite(v); });
}

}  // namespace

Simulation::Simulation(model::ModelPtr model)
    : model_(std::move(model)),
      shipped_(mj_copyModel(nullptr, model_.get())),
      data_(model::MakeData(model_.get())),
      fingerprint_(model::InterfaceFingerprint(model_.get())),
      evaluator_(model_.get()) {
  mj_forward(model_.get(), data_.get());
  HoldCurrentPosture();
}

void Simulation::Reset(const ResetRequest& request) {
  if (request.target && !has_target()) {
    throw std::runtime_error("this scene has no target marker (mocap body); drop the target");
  }
  // An unknown keyframe throws here, before the plant changes the running episode's model.
  if (mj_name2id(model_.get(), mjOBJ_KEY, request.keyframe.c_str()) < 0) {
    model::ResetToKeyframe(model_.get(), data_.get(), request.keyframe, request.seed,
                           request.noise);
  }
  if (has_plant() || plant_applied_) {
    // Draws and copies only: the values were checked against this scene in SetPlant. A reset
    // without a plant after one with it copies the shipped scene back.
    plant_ = plant::Draw(plant_randomization_, request.seed, fixed_plant_);
    plant::ApplyPlantTo(plant_, shipped_.get(), model_.get());
    plant_applied_ = !plant_.IsDefault();
  }
  model::ResetToKeyframe(model_.get(), data_.get(), request.keyframe, request.seed, request.noise);
  // On the episode's plant (a kick's impulse is the kicked subtree's mass times |delta_v|); the
  // spec was checked against this scene in SetDisturbances, which no plant key changes the bodies
  // or joints of.
  schedule_.reset();
  started_.clear();
  if (has_disturbances()) schedule_.emplace(disturbance_spec_, request.seed, model_.get());
  if (request.target) {
    SetTarget(*request.target);
    mj_forward(model_.get(), data_.get());  // the reset state's sensors see the target
  }
  episode_id_ = request.episode_id;
  physics_step_ = 0;
  has_plan_ = false;
  applied_plan_seq_ = plan_seq_ = plan_answers_seq_ = -1;
  control_source_ = ControlSource::kIdle;
  diverged_ = false;
  divergence_reason_.clear();
  HoldCurrentPosture();
}

void Simulation::SetPlant(const plant::PlantSpec& fixed,
                          const plant::PlantRandomization& randomization) {
  plant::ValidatePlantSpec(fixed, shipped_.get());
  // What needs the model (the payload body, the servo groups) is the same for every seed; the
  // values drawn are within the ranges ValidatePlantRandomization checked.
  try {
    plant::ValidatePlantSpec(plant::Draw(randomization, 0, fixed), shipped_.get());
  } catch (const plant::PlantError& e) {
    throw plant::PlantError(plant::InSection(e.what(), "plant_randomization"));
  }
  fixed_plant_ = fixed;
  plant_randomization_ = randomization;
}

void Simulation::SetDisturbances(const disturbances::DisturbanceSpec& spec) {
  if (!spec.IsEmpty()) disturbances::Validate(spec, shipped_.get());
  disturbance_spec_ = spec;
}

void Simulation::SetTarget(const std::array<double, 3>& position) {
  if (!has_target()) throw std::runtime_error("this scene has no target marker (mocap body)");
  // No mj_forward: sensordata keeps meaning "computed by the last physics step" (HumanoidBench's
  // lag); the next step's sensors see the new target.
  std::copy(position.begin(), position.end(), data_->mocap_pos);
}

// Position servos hold a posture when their targets equal the joint angles; after a reset that is
// the reset posture, afterwards the fallback simply keeps the last controls.
void Simulation::HoldCurrentPosture() {
  const mjModel* m = model_.get();
  for (int i = 0; i < m->nu; ++i) {
    double target = 0;
    if (m->actuator_trntype[i] == mjTRN_JOINT) {
      const int joint = m->actuator_trnid[2 * i];
      target = data_->qpos[m->jnt_qposadr[joint]];
    }
    if (m->actuator_ctrllimited[i]) {
      target = std::clamp(target, m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
    }
    data_->ctrl[i] = target;
  }
}

PlanDecision Simulation::ValidatePlan(const hbmpc_msgs::plan_t& msg, ValidatedPlan* out) const {
  PlanDecision decision;
  if (msg.episode_id != episode_id_) {
    decision.reason = "other_episode";
    decision.detail = "plan is for episode " + std::to_string(msg.episode_id) + ", the sim runs " +
                      std::to_string(episode_id_);
    return decision;
  }
  const plan::PlanValidation validation =
      plan::FromMessage(msg, model_.get(), fingerprint_, &out->plan);
  if (!validation.ok()) {
    decision.reason = plan::RejectionName(validation.rejection);
    decision.detail = validation.detail;
    return decision;
  }
  out->seq = msg.seq;
  out->answers_state_seq = msg.answers_state_seq;
  // From the answered state, not the first knot: a realtime planner may start its plan later.
  out->state_time = static_cast<double>(msg.utime) * 1e-6;
  decision.accepted = true;
  return decision;
}

PlanDecision Simulation::AdoptPlan(ValidatedPlan* validated) {
  PlanDecision decision;
  const bool older = validated->answers_state_seq < plan_answers_seq_;
  const bool not_newer =
      validated->answers_state_seq == plan_answers_seq_ && validated->seq <= plan_seq_;
  if (has_plan_ && (older || not_newer)) {
    decision.reason = older ? "stale" : "duplicate";
    decision.detail = "plan " + std::to_string(validated->seq) + " answers state " +
                      std::to_string(validated->answers_state_seq) + "; plan " +
                      std::to_string(plan_seq_) + " answering state " +
                      std::to_string(plan_answers_seq_) + " is applied";
    return decision;
  }
  plan_ = std::move(validated->plan);
  has_plan_ = true;
  plan_seq_ = validated->seq;
  plan_answers_seq_ = validated->answers_state_seq;
  plan_state_time_ = validated->state_time;
  decision.accepted = true;
  return decision;
}

PlanDecision Simulation::OfferPlan(const hbmpc_msgs::plan_t& msg) {
  ValidatedPlan validated;
  const PlanDecision decision = ValidatePlan(msg, &validated);
  return decision.accepted ? AdoptPlan(&validated) : decision;
}

bool Simulation::Step() {
  if (diverged_) return false;
  mjData* d = data_.get();
  if (!has_plan_) {
    control_source_ = ControlSource::kHoldNoPlan;
  } else if (evaluator_.Evaluate(plan_, d->time, d->qpos, d->qvel, d->act, d->ctrl)) {
    control_source_ = ControlSource::kPlan;
    applied_plan_seq_ = plan_seq_;
    applied_plan_age_ = d->time - plan_state_time_;
    past_feedback_ = plan_.num_feedback_knots > 0 && !plan_.FeedbackAt(d->time);
  } else {
    control_source_ = ControlSource::kHoldPlanExpired;
  }
  if (schedule_) {
    started_ = schedule_->Apply(physics_step_, d).started;
  }
  mj_step(model_.get(), d);
  ++physics_step_;
  CheckDivergence();
  return true;
}

// MuJoCo resets the state itself on a bad acceleration (mjWARN_BADQACC) and carries on; a warning
// or a non-finite state means the episode can no longer be trusted, so it is reported, not hidden.
void Simulation::CheckDivergence() {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  for (int w = 0; w < mjNWARNING; ++w) {
    if (w == mjWARN_CONTACTFULL || w == mjWARN_CNSTRFULL) continue;  // capacity, not physics
    if (d->warning[w].number > 0) {
      diverged_ = true;
      divergence_reason_ = "MuJoCo warning " + std::to_string(w) + " at physics step " +
                           std::to_string(physics_step_) + " (index " +
                           std::to_string(d->warning[w].lastinfo) + ")";
      return;
    }
  }
  if (!AllFinite(d->qpos, m->nq) || !AllFinite(d->qvel, m->nv) || !AllFinite(d->act, m->na)) {
    diverged_ = true;
    divergence_reason_ = "non-finite state at physics step " + std::to_string(physics_step_);
  }
}

void Simulation::FillState(hbmpc_msgs::robot_state_t* msg) const {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  msg->utime = std::llround(d->time * 1e6);
  msg->model_fingerprint = fingerprint_;
  msg->episode_id = episode_id_;
  msg->physics_step = physics_step_;
  msg->time = d->time;
  msg->control_source = static_cast<int8_t>(control_source_);
  msg->applied_plan_seq = control_source_ == ControlSource::kPlan ? applied_plan_seq_ : -1;
  msg->diverged = diverged_;
  msg->source = hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH;
  msg->trusted = 1;  // the simulator's exact state; its std fields stay 0
  msg->nq = m->nq;
  msg->qpos.assign(d->qpos, d->qpos + m->nq);
  msg->nv = m->nv;
  msg->qvel.assign(d->qvel, d->qvel + m->nv);
  msg->na = m->na;
  msg->act.assign(d->act, d->act + m->na);
  msg->nu = m->nu;
  msg->ctrl.assign(d->ctrl, d->ctrl + m->nu);
  msg->nmocap = m->nmocap;
  msg->mocap_pos.resize(m->nmocap);
  msg->mocap_quat.resize(m->nmocap);
  for (int i = 0; i < m->nmocap; ++i) {
    msg->mocap_pos[i].assign(d->mocap_pos + 3 * i, d->mocap_pos + 3 * i + 3);
    msg->mocap_quat[i].assign(d->mocap_quat + 4 * i, d->mocap_quat + 4 * i + 4);
  }
  msg->nsensordata = m->nsensordata;
  msg->sensordata.assign(d->sensordata, d->sensordata + m->nsensordata);
}

}  // namespace hbmpc::sim_server
