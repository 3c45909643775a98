#include "viewer/planned_trace.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace hbmpc::viewer {
namespace {

void RequireSize(const char* field, int got, int want) {
  if (got != want) {
    throw std::runtime_error("state." + std::string(field) + " has " + std::to_string(got) +
                             " entries but the scene has " + std::to_string(want) +
                             ": the state comes from another scene (pass --scene)");
  }
}

// Torso in orange, left hand in blue, right hand in green: told apart at a glance.
const std::array<float, 4> kColours[] = {
    {1.0f, 0.6f, 0.1f, 0.9f}, {0.2f, 0.5f, 1.0f, 0.9f}, {0.2f, 0.9f, 0.3f, 0.9f}};

}  // namespace

void ApplyState(const mjModel* m, const hbmpc_msgs::robot_state_t& s, mjData* d) {
  RequireSize("qpos", s.nq, m->nq);
  RequireSize("qvel", s.nv, m->nv);
  RequireSize("act", s.na, m->na);
  RequireSize("mocap_pos", s.nmocap, m->nmocap);
  // From a clean slate, so that the solver's warm start (and thus a rollout from this state) does
  // not depend on what was drawn before: the same moment always gives the same picture.
  mj_resetData(m, d);
  std::copy(s.qpos.begin(), s.qpos.end(), d->qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d->qvel);
  std::copy(s.act.begin(), s.act.end(), d->act);
  for (int i = 0; i < m->nmocap; ++i) {
    for (int k = 0; k < 3; ++k) d->mocap_pos[3 * i + k] = s.mocap_pos[i][k];
    for (int k = 0; k < 4; ++k) d->mocap_quat[4 * i + k] = s.mocap_quat[i][k];
  }
  if (s.nu == m->nu) std::copy(s.ctrl.begin(), s.ctrl.end(), d->ctrl);
  d->time = s.time;
  mj_forward(m, d);
}

PlannedTrace::PlannedTrace(const mjModel* m, std::vector<std::string> sites)
    : model_(m), data_(mj_makeData(m)), evaluator_(m) {
  for (const std::string& name : sites) {
    const int id = mj_name2id(m, mjOBJ_SITE, name.c_str());
    if (id >= 0) sites_.push_back(id);
  }
}

PlannedTrace::~PlannedTrace() { mj_deleteData(data_); }

std::vector<Trace> PlannedTrace::Rollout(const hbmpc_msgs::robot_state_t& state,
                                         const plan::Plan& plan, double horizon_s,
                                         double sample_s) {
  std::vector<Trace> traces(sites_.size());
  if (plan.NumKnots() == 0 || plan.nu != model_->nu) return {};
  ApplyState(model_, state, data_);
  for (mjWarningStat& w : data_->warning) w.number = 0;
  const double end = std::min(state.time + horizon_s, plan.EndTime());
  const int every = std::max(1, static_cast<int>(std::lround(sample_s / model_->opt.timestep)));
  auto sample = [&] {
    for (size_t i = 0; i < sites_.size(); ++i) {
      const mjtNum* x = data_->site_xpos + 3 * sites_[i];
      traces[i].points.push_back({x[0], x[1], x[2]});
    }
  };
  sample();
  for (int step = 1; data_->time + 0.5 * model_->opt.timestep < end; ++step) {
    if (!evaluator_.Evaluate(plan, data_->time, data_->qpos, data_->qvel, data_->act,
                             data_->ctrl)) {
      break;
    }
    mj_step(model_, data_);
    // A diverging rollout draws nothing past the point where it went wrong.
    if (data_->warning[mjWARN_BADQACC].number > 0) break;
    if (step % every == 0) {
      mj_kinematics(model_, data_);
      sample();
    }
  }
  for (size_t i = 0; i < traces.size(); ++i) traces[i].rgba = kColours[i % 3];
  if (traces.empty() || traces[0].points.size() < 2) return {};
  return traces;
}

}  // namespace hbmpc::viewer
