#pragma once
// What the three H1 task costs share: the sensors and keyframe they read, the shaped/hb variant
// switch, the HumanoidBench term and named task goals on top of the base's term parameters.

#include <mujoco/mujoco.h>

#include <string>
#include <string_view>
#include <vector>

#include "costs/cost.h"
#include "costs/h1_sensors.h"
#include "rewards/reward.h"
#include "rewards/task_kind.h"

namespace hbmpc::costs {

// "shaped": the mpc-port.md table's weights with the hb term at 0 (the paper's MPC-ours).
// "hb": only the hb term r_max − r_hb, weight 1; every other term kept at weight 0 so that both
// variants accept the same parameter names (the paper's MPC-hb).
enum class CostVariant { kShaped, kHb };

// Throws std::invalid_argument naming the allowed values ("shaped", "hb").
CostVariant ParseCostVariant(std::string_view name);
std::string_view CostVariantName(CostVariant variant);

// The H1's actuated joints: 19 hinges after the free base, one position servo each, same order.
inline constexpr int kH1Joints = 19;
inline constexpr int kH1FirstJointQpos = 7;
inline constexpr int kH1FirstJointDof = 6;

class H1TaskCost : public Cost {
 public:
  H1TaskCost(const H1TaskCost&) = delete;
  H1TaskCost& operator=(const H1TaskCost&) = delete;

  // Task goals ("goal.<name>") first, then the base's "weight.<term>", "<term>.p", "<term>.q".
  void SetParameter(const std::string& name, double value) override;
  std::vector<std::string> ParameterNames() const override;

  // Current value of a goal, e.g. GoalValue("goal.speed"). Throws std::invalid_argument if the task
  // declares no such goal.
  double GoalValue(std::string_view name) const;
  void GoalValues(std::vector<std::string>* names, std::vector<double>* values) const override;

  CostVariant variant() const { return variant_; }

 protected:
  // Resolves the sensors and the `home` keyframe and checks the joint/actuator layout above.
  // Throws std::runtime_error saying what the model lacks.
  H1TaskCost(const mjModel* m, rewards::TaskKind task, CostVariant variant);

  // `terms` in the table's order with the table's (shaped) weights; the first must be "hb". The
  // variant then decides the weights.
  void DeclareTerms(std::vector<CostTerm> terms);
  // Returns the index for goal(); call in the constructor, before any Residual.
  int DeclareGoal(std::string name, double value);
  double goal(int index) const { return goals_[index].value; }
  // Called with a finite value before a goal changes; throws std::invalid_argument to refuse it.
  virtual void ValidateGoal(const std::string& name, double value) const;

  H1Readings Read(const double* sensordata) const { return ReadH1Sensors(sensors_, sensordata); }

  // Each Append* writes its term's entries at r and returns the position after them.
  // hb: r_max − r_hb from the one HumanoidBench reward implementation (rewards/).
  double* AppendHb(const ResidualInputs& in, const rewards::Goals& goals, double* r) const;
  // qvel of the 19 robot hinges.
  double* AppendJointVelocity(const ResidualInputs& in, double* r) const;
  // Robot hinge qpos − `home`.
  double* AppendPosture(const ResidualInputs& in, double* r) const;
  // ctrl − `home` hinge angles: the servos' targets are joint angles.
  double* AppendControl(const ResidualInputs& in, double* r) const;
  // Free-base qpos[0:7] − `home` (position and quaternion entries as they are).
  double* AppendBasePosition(const ResidualInputs& in, double* r) const;

  // Index of the `home` keyframe (Push reads its mocap target from it).
  int home_key() const { return home_key_; }

 private:
  struct NamedGoal {
    std::string name;
    double value;
  };

  CostVariant variant_;
  H1SensorAddresses sensors_;
  int home_key_ = -1;
  std::vector<double> home_qpos_;  // nq
  std::vector<NamedGoal> goals_;
  int nsensordata_;
  int nu_;
  // The scored HumanoidBench reward (actuator-force small_control), not the port's ctrl variant.
  rewards::Reward hb_reward_;
};

}  // namespace hbmpc::costs
