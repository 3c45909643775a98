#pragma once
// The H1 task costs by name: what planners and the config layer construct.

#include <mujoco/mujoco.h>

#include <memory>
#include <string_view>

#include "costs/cost.h"

namespace hbmpc::costs {

// task: "stand", "walk", "push"; variant: "shaped", "hb" (see h1_task_cost.h). The model must be
// the task's scene (or one with the same interface, e.g. the planner's copy with another
// timestep): Push needs the push scene. Throws std::invalid_argument for an unknown name, listing
// the allowed ones, and std::runtime_error when the model lacks what the cost reads.
//
// Parameters (Cost::SetParameter): "weight.<term>", "<term>.p", "<term>.q" for each term, plus
//   stand: goal.head_height;  walk: goal.torso_height, goal.speed, goal.direction (degrees);
//   push: goal.head_height, and the target through SetTarget or each state (BeginPlanning).
// Walk also takes the episode's announced goals (AnnounceGoals).
std::unique_ptr<Cost> MakeTaskCost(const mjModel* m, std::string_view task,
                                   std::string_view variant);

}  // namespace hbmpc::costs
