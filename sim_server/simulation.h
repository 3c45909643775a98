#pragma once
// The physics of sim_server without any transport: MuJoCo stepping under the latest accepted plan,
// episode resets, the target marker, and divergence detection. sim_server's LCM loop drives it;
// unit tests drive it directly.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "disturbances/schedule.h"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "plan/evaluator.h"
#include "plan/plan.h"
#include "plan/plan_message.h"
#include "plant/plant.h"

namespace hbmpc::sim_server {

// Matches robot_state_t's CONTROL_* constants.
enum class ControlSource : int8_t { kIdle = 0, kPlan = 1, kHoldNoPlan = 2, kHoldPlanExpired = 3 };

struct ResetRequest {
  int64_t episode_id = 0;
  std::string keyframe = "home";
  uint64_t seed = 0;
  double noise = 0.01;                          // half-width of the uniform qpos noise
  std::optional<std::array<double, 3>> target;  // mocap marker position, if the scene has one
};

// A received plan that passed validation, with what adopting it needs from its message.
struct ValidatedPlan {
  plan::Plan plan;
  int64_t seq = -1;
  int64_t answers_state_seq = -1;
  double state_time = 0;  // sim time of the state it answers (s)
};

// Why an offered plan was not adopted: a PlanRejection from validation, or one of these.
struct PlanDecision {
  bool accepted = false;
  std::string reason;  // stable counter suffix, e.g. "wrong_model", "stale", "other_episode"
  std::string detail;
};

class Simulation {
 public:
  explicit Simulation(model::ModelPtr model);

  const mjModel* model() const { return model_.get(); }
  const mjData* data() const { return data_.get(); }
  int64_t fingerprint() const { return fingerprint_; }

  // Resets to the keyframe with seeded noise. Holds the reset posture until a plan arrives.
  // Throws std::runtime_error for an unknown keyframe or a target on a scene without a marker.
  // With a plant (SetPlant), each reset first makes the sim's model the shipped scene with the
  // episode's plant applied: Draw(randomization, request.seed, fixed), then ApplyPlantTo.
  void Reset(const ResetRequest& request);

  // The plant of every later episode: `fixed` with the randomized keys drawn at each reset from
  // the reset's seed (plant/README.md). The planner never sees it: the fingerprint is the
  // interface's, which no plant key changes. Both default: later resets restore the shipped scene.
  // Throws plant::PlantError naming the key when a value does not fit this scene (an unknown
  // payload body, a servo group without servos, a push_box key without the box).
  void SetPlant(const plant::PlantSpec& fixed, const plant::PlantRandomization& randomization);
  bool has_plant() const { return !fixed_plant_.IsDefault() || !plant_randomization_.IsEmpty(); }
  const plant::PlantSpec& fixed_plant() const { return fixed_plant_; }
  const plant::PlantRandomization& plant_randomization() const { return plant_randomization_; }
  // The plant the sim's model has now: the last reset's draw (default before any reset).
  const plant::PlantSpec& plant() const { return plant_; }
  // Disturbances of every later episode (disturbances/README.md): each reset builds the episode's
  // Schedule from the reset's seed (the plant's seed; the schedule's draws are a stream of their
  // own) on the model with the episode's plant, and Step applies it before each mj_step. Throws
  // disturbances::DisturbanceError naming the key when the spec does not fit this scene (an
  // unknown body, a kick on a body without a free joint). An empty spec: nothing is applied.
  void SetDisturbances(const disturbances::DisturbanceSpec& spec);
  const disturbances::DisturbanceSpec& disturbance_spec() const { return disturbance_spec_; }
  bool has_disturbances() const { return !disturbance_spec_.IsEmpty(); }
  // The disturbances that started at the last Step (publish one disturbance_t each).
  const std::vector<disturbances::Disturbance>& started_disturbances() const { return started_; }
  // The scene as loaded, which the planner's model matches.
  const mjModel* shipped_model() const { return shipped_.get(); }
  void SetTarget(const std::array<double, 3>& position);
  bool has_target() const { return model_->nmocap > 0; }

  // Validates a received plan and adopts it unless it belongs to another episode, or answers an
  // older state than the current plan, or is a duplicate of it.
  // ValidatePlan, then AdoptPlan.
  PlanDecision OfferPlan(const hbmpc_msgs::plan_t& msg);
  // OfferPlan's validation alone (episode, model, sizes, finite values), into `out` when it
  // passes: for a plan held back before it is adopted (the lockstep sim's plan delay).
  PlanDecision ValidatePlan(const hbmpc_msgs::plan_t& msg, ValidatedPlan* out) const;
  // Adopts a validated plan (moved from) unless it answers an older state than the current plan or
  // is a duplicate of it.
  PlanDecision AdoptPlan(ValidatedPlan* validated);

  // One physics step: controls from the plan (or the fallback hold), the episode's disturbances
  // at this step, then mj_step. Returns false, without stepping, once the simulation has diverged.
  bool Step();

  void FillState(hbmpc_msgs::robot_state_t* msg) const;

  int64_t episode_id() const { return episode_id_; }
  int64_t physics_step() const { return physics_step_; }
  double time() const { return data_->time; }
  ControlSource control_source() const { return control_source_; }
  int64_t applied_plan_seq() const { return applied_plan_seq_; }
  int64_t plan_answers_state_seq() const { return plan_answers_seq_; }
  // Sim time (s) between the state the applied plan answers and the last step taken under it.
  double applied_plan_age() const { return applied_plan_age_; }
  // The last step ran a plan that carries feedback past its feedback knots (feed-forward only):
  // the plan outlived what its planner expected.
  bool past_feedback() const { return past_feedback_; }
  bool has_plan() const { return has_plan_; }
  bool diverged() const { return diverged_; }
  const std::string& divergence_reason() const { return divergence_reason_; }

 private:
  void HoldCurrentPosture();
  void CheckDivergence();

  model::ModelPtr model_;
  // A pristine copy of the scene as loaded: each episode's plant is applied to a fresh copy of it
  // (into model_, whose address the evaluator and data_ keep).
  model::ModelPtr shipped_;
  plant::PlantSpec fixed_plant_;
  plant::PlantRandomization plant_randomization_;
  plant::PlantSpec plant_;
  bool plant_applied_ = false;  // model_ differs from shipped_ (a plant was applied at a reset)
  disturbances::DisturbanceSpec disturbance_spec_;
  std::optional<disturbances::Schedule> schedule_;  // this episode's (with disturbances)
  std::vector<disturbances::Disturbance> started_;
  model::DataPtr data_;
  int64_t fingerprint_;
  plan::PlanEvaluator evaluator_;
  plan::Plan plan_;
  bool has_plan_ = false;
  int64_t applied_plan_seq_ = -1;
  double applied_plan_age_ = 0;
  bool past_feedback_ = false;
  double plan_state_time_ = 0;  // sim time of the state the plan answers
  int64_t plan_seq_ = -1;
  int64_t plan_answers_seq_ = -1;
  int64_t episode_id_ = 0;
  int64_t physics_step_ = 0;
  ControlSource control_source_ = ControlSource::kIdle;
  bool diverged_ = false;
  std::string divergence_reason_;
};

}  // namespace hbmpc::sim_server
