#pragma once
// Rolling a plan out on the planning model: the prediction every planner's cost rests on.
//
// Convention (the MJPC port's Trajectory::Rollout): a trajectory of T knots covers T − 1 physics
// steps of the planning model's timestep. For t = 0 … T−2: u_t = policy(t_k, x_t) (the plan
// evaluated by plan::PlanEvaluator, the code the sim runs), mj_step, and knot t records x_t, u_t,
// the sensordata mj_step computed at (x_t, u_t) before integrating, r(x_t, u_t) and its stage cost.
// The last knot holds u_{T−1} = u_{T−2} and gets mj_forward at x_{T−1} for its sensordata (T = 1:
// u_0 from the policy). The return is the mean stage cost over the T knots.
//
// Where the plan has run out (t past its last knot) the controls are held, as the sim's fallback
// does; before the first step they are the state's ctrl (zero when it has none).
//
// Divergence: a MuJoCo warning (bad qpos/qvel/qacc/ctrl, contact or constraint buffer full) or a
// non-finite state, control, residual or cost ends the rollout at that knot with return +inf.
// MuJoCo reports its bad-value warnings through mju_user_warning (stdout by default): processes
// route that to their log (model/mujoco_log.h).

#include <mujoco/mujoco.h>

#include <memory>

#include "costs/cost.h"
#include "mpc_server/planner.h"
#include "mpc_server/rollout/trajectory.h"
#include "plan/evaluator.h"
#include "plan/plan.h"

namespace hbmpc::mpc_server::rollout {

// Puts the planned-from state into d and resets every other input of mj_step to mj_resetData's
// values (solver warm start, applied forces, userdata, warnings), so that nothing a previous
// rollout left in d reaches this one and results do not depend on which mjData ran them. Empty
// act/ctrl are zero, empty mocap arrays the model's mocap body poses. Throws std::invalid_argument
// when a non-empty array does not match the model's size (qpos and qvel must always match).
void SetPlannerState(const mjModel* m, const mpc_server::PlannerState& state, mjData* d);

// Clears what a previous use of d could pass on to the next mj_step or mjd_transitionFD (warnings,
// solver warm start, applied forces, userdata, mocap poses back to the model's): what
// mj_resetData would do for mj_step's inputs, without clearing the whole stack (≈ 11 MB for the H1
// scenes, 0.1 ms per call, memory-bound so it does not scale over threads).
void ResetStepInputs(const mjModel* m, mjData* d);

// Whether d's time and state (qpos, qvel, act) are all finite.
bool StateIsFinite(const mjModel* m, const mjData* d);

// The size checks SetPlannerState makes, for planners that validate a state when it arrives.
void CheckPlannerState(const mjModel* m, const mpc_server::PlannerState& state);

// Rolls `policy` out from `state` for trajectory->steps() knots (see above) and returns the
// return. `trajectory` must be sized for m and cost.residual_dim() (Trajectory::Resize); throws
// std::invalid_argument otherwise. Allocates nothing. `policy` must fit m (plan::ValidatePlan).
double Rollout(const mjModel* m, mjData* d, plan::PlanEvaluator* evaluator,
               const mpc_server::PlannerState& state, const plan::Plan& policy,
               const costs::Cost& cost, Trajectory* trajectory);

// The per-thread scratch a rollout needs: its own mjData and PlanEvaluator. Planners keep one per
// pool thread. The model must outlive the worker.
class RolloutWorker {
 public:
  explicit RolloutWorker(const mjModel* m);

  double Rollout(const mpc_server::PlannerState& state, const plan::Plan& policy,
                 const costs::Cost& cost, Trajectory* trajectory) {
    return rollout::Rollout(model_, data_.get(), &evaluator_, state, policy, cost, trajectory);
  }

  const mjModel* model() const { return model_; }
  mjData* data() { return data_.get(); }

 private:
  struct DataDeleter {
    void operator()(mjData* d) const { mj_deleteData(d); }
  };

  const mjModel* model_;
  std::unique_ptr<mjData, DataDeleter> data_;
  plan::PlanEvaluator evaluator_;
};

}  // namespace hbmpc::mpc_server::rollout
