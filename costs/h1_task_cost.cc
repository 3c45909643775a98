#include "costs/h1_task_cost.h"

#include <cmath>
#include <span>
#include <stdexcept>
#include <utility>

namespace hbmpc::costs {
namespace {

constexpr std::string_view kHbTerm = "hb";

// Throws std::runtime_error unless the model is the H1 layout the residuals index by position:
// a free base, then 19 hinges with one joint-driven actuator each, in the same order.
void CheckH1Layout(const mjModel* m) {
  std::string problems;
  if (m->njnt < 1 + kH1Joints || m->jnt_type[0] != mjJNT_FREE) {
    problems += "\n  the first joint must be the free base, followed by 19 hinges";
  } else {
    for (int j = 1; j <= kH1Joints; ++j) {
      if (m->jnt_type[j] != mjJNT_HINGE || m->jnt_qposadr[j] != kH1FirstJointQpos + (j - 1) ||
          m->jnt_dofadr[j] != kH1FirstJointDof + (j - 1)) {
        problems += "\n  joint " + std::to_string(j) + " is not the robot hinge expected there";
      }
    }
  }
  if (m->nu != kH1Joints) {
    problems += "\n  expected 19 actuators, found " + std::to_string(m->nu);
  } else {
    for (int i = 0; i < m->nu; ++i) {
      if (m->actuator_trntype[i] != mjTRN_JOINT || m->actuator_trnid[2 * i] != i + 1) {
        problems +=
            "\n  actuator " + std::to_string(i) + " does not drive joint " + std::to_string(i + 1);
      }
    }
  }
  if (!problems.empty()) {
    throw std::runtime_error("H1 task cost: the model is not the H1 layout of assets/h1:" +
                             problems);
  }
}

int RequireHomeKey(const mjModel* m) {
  const int key = mj_name2id(m, mjOBJ_KEY, "home");
  if (key < 0) {
    throw std::runtime_error(
        "H1 task cost: the model has no keyframe 'home' (posture and control targets)");
  }
  return key;
}

}  // namespace

CostVariant ParseCostVariant(std::string_view name) {
  if (name == "shaped") return CostVariant::kShaped;
  if (name == "hb") return CostVariant::kHb;
  throw std::invalid_argument("unknown cost variant '" + std::string(name) +
                              "'; allowed: shaped, hb");
}

std::string_view CostVariantName(CostVariant variant) {
  return variant == CostVariant::kHb ? "hb" : "shaped";
}

H1TaskCost::H1TaskCost(const mjModel* m, rewards::TaskKind task, CostVariant variant)
    : variant_(variant),
      sensors_(ResolveH1Sensors(m, task == rewards::TaskKind::kPush)),
      home_key_(RequireHomeKey(m)),
      home_qpos_(m->key_qpos + home_key_ * m->nq, m->key_qpos + (home_key_ + 1) * m->nq),
      nsensordata_(m->nsensordata),
      nu_(m->nu),
      hb_reward_(m, task, rewards::RewardVariant::kHumanoidBench) {
  CheckH1Layout(m);
}

void H1TaskCost::DeclareTerms(std::vector<CostTerm> terms) {
  if (terms.empty() || terms.front().name != kHbTerm) {
    throw std::logic_error("H1 task cost: the first term must be 'hb'");
  }
  if (variant_ == CostVariant::kHb) {
    for (CostTerm& term : terms) term.weight = term.name == kHbTerm ? 1.0 : 0.0;
  } else {
    terms.front().weight = 0.0;
  }
  SetTerms(std::move(terms));
}

int H1TaskCost::DeclareGoal(std::string name, double value) {
  goals_.push_back({std::move(name), value});
  return static_cast<int>(goals_.size()) - 1;
}

void H1TaskCost::SetParameter(const std::string& name, double value) {
  for (NamedGoal& goal : goals_) {
    if (goal.name != name) continue;
    if (!std::isfinite(value)) {
      throw std::invalid_argument("cost parameter '" + name + "' must be finite");
    }
    ValidateGoal(name, value);
    goal.value = value;
    return;
  }
  Cost::SetParameter(name, value);
}

void H1TaskCost::ValidateGoal(const std::string& /*name*/, double /*value*/) const {}

std::vector<std::string> H1TaskCost::ParameterNames() const {
  std::vector<std::string> names;
  for (const NamedGoal& goal : goals_) names.push_back(goal.name);
  for (std::string& name : Cost::ParameterNames()) names.push_back(std::move(name));
  return names;
}

double H1TaskCost::GoalValue(std::string_view name) const {
  for (const NamedGoal& goal : goals_) {
    if (goal.name == name) return goal.value;
  }
  throw std::invalid_argument("no task goal '" + std::string(name) + "'");
}

void H1TaskCost::GoalValues(std::vector<std::string>* names, std::vector<double>* values) const {
  // resize + assign rather than clear + push_back: the strings keep their buffers.
  names->resize(goals_.size());
  values->resize(goals_.size());
  for (size_t i = 0; i < goals_.size(); ++i) {
    (*names)[i] = goals_[i].name;
    (*values)[i] = goals_[i].value;
  }
}

double* H1TaskCost::AppendHb(const ResidualInputs& in, const rewards::Goals& goals,
                             double* r) const {
  const rewards::RewardResult result =
      hb_reward_.Compute(std::span<const double>(in.sensordata, nsensordata_),
                         std::span<const double>(in.ctrl, nu_), goals);
  *r = hb_reward_.max_reward() - result.reward;
  return r + 1;
}

double* H1TaskCost::AppendJointVelocity(const ResidualInputs& in, double* r) const {
  for (int i = 0; i < kH1Joints; ++i) *r++ = in.qvel[kH1FirstJointDof + i];
  return r;
}

double* H1TaskCost::AppendPosture(const ResidualInputs& in, double* r) const {
  for (int i = kH1FirstJointQpos; i < kH1FirstJointQpos + kH1Joints; ++i) {
    *r++ = in.qpos[i] - home_qpos_[i];
  }
  return r;
}

double* H1TaskCost::AppendControl(const ResidualInputs& in, double* r) const {
  for (int i = 0; i < kH1Joints; ++i) *r++ = in.ctrl[i] - home_qpos_[kH1FirstJointQpos + i];
  return r;
}

double* H1TaskCost::AppendBasePosition(const ResidualInputs& in, double* r) const {
  for (int i = 0; i < kH1FirstJointQpos; ++i) *r++ = in.qpos[i] - home_qpos_[i];
  return r;
}

}  // namespace hbmpc::costs
