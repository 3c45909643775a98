// The planner's hot path on the real H1 tasks does not allocate once warm: everything mpc_server
// does between receiving a state and handing the encoded plan and status to LCM — the state into
// the planner, the cost's goals from it (the Push target), the latency prediction, the
// iterations, the plan out, both messages filled and encoded — reuses storage sized by the first
// plan. (The toy-system tests in tests/mpc_server/ilqg and tests/mpc_server/sampling check Iterate
// alone; this is the whole path on the models the project plans on.)

#include <gtest/gtest.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "costs/task_cost.h"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/latency_compensator.h"
#include "mpc_server/planner.h"
#include "mpc_server/sampling/sampling_planner.h"
#include "mpc_server/state_message.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan.h"
#include "plan/plan_message.h"
#include "sim_server/simulation.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::mpc_server {
namespace {

// The storage mpc_server keeps between plans (server.h), and one pass over it as
// MpcServer makes it (LoadPlanned, the iterations, Publish; the schedule in plan_schedule.h).
struct HotPath {
  PlannerState state;
  plan::Plan plan;
  hbmpc_msgs::plan_t plan_msg{};
  hbmpc_msgs::planner_status_t status_msg{};
  std::vector<uint8_t> encoded;

  template <class T>
  void Encode(const T& msg) {
    const int size = msg.getEncodedSize();
    if (static_cast<int>(encoded.size()) < size) encoded.resize(size);
    ASSERT_EQ(msg.encode(encoded.data(), 0, size), size);
  }

  void Pass(const hbmpc_msgs::robot_state_t& received, Planner* planner, costs::Cost* cost,
            LatencyCompensator* compensator, ThreadPool* pool, int iterations) {
    FromStateMessage(received, &state);
    cost->BeginPlanning(
        {.time = received.time, .nmocap = received.nmocap, .mocap_pos = state.mocap_pos.data()});
    compensator->Predict(&state);
    planner->SetState(state);
    for (int i = 0; i < iterations; ++i) planner->Iterate(pool);
    planner->GetPlan(&plan);
    ASSERT_GT(plan.NumKnots(), 0);
    plan::ToMessage(plan, &plan_msg);
    plan_msg.utime = received.utime;
    plan_msg.answers_state_seq = received.seq;
    plan_msg.planner = planner->name();
    Encode(plan_msg);
    compensator->SetAppliedPlan(plan, received.time);
    status_msg.utime = received.utime;
    status_msg.planner = planner->name();
    status_msg.total_return = planner->stats().total_return;
    cost->GoalValues(&status_msg.goal_names, &status_msg.goal_values);
    status_msg.num_goals = static_cast<int32_t>(status_msg.goal_names.size());
    Encode(status_msg);
  }
};

// Three warm passes on successive sim states, then three counted ones.
void ExpectWarmPassesDoNotAllocate(const std::string& task, Planner* planner, costs::Cost* cost,
                                   sim_server::Simulation* sim) {
  planner->SetCost(cost);
  ThreadPool pool(2);
  LatencyCompensator compensator(sim->model());
  compensator.ObserveDelay(0.0, 0.006);  // predict 3 physics steps ahead, as in realtime
  HotPath path;
  hbmpc_msgs::robot_state_t received{};
  auto next_state = [&] {
    for (int i = 0; i < 5; ++i) sim->Step();
    sim->FillState(&received);
  };
  for (int pass = 0; pass < 3; ++pass) {
    next_state();
    path.Pass(received, planner, cost, &compensator, &pool, 1);
  }
  int64_t count = 0;
  for (int pass = 0; pass < 3; ++pass) {
    next_state();  // the sim's work, not the planner's: not counted
    hbmpc::testing::CountAllocations allocations;
    path.Pass(received, planner, cost, &compensator, &pool, 2);
    count += allocations.count();
  }
  EXPECT_EQ(count, 0) << task << ": allocations on the warm hot path";
}

TEST(PlanningHotPath, IlqgStandDoesNotAllocateOnceWarm) {
  sim_server::Simulation sim(model::LoadModel(model::ResolveScene("stand")));
  sim.Reset({.episode_id = 1, .seed = 0, .noise = 0.01});
  const auto cost = costs::MakeTaskCost(sim.model(), "stand", "shaped");
  ilqg::Ilqg planner(sim.model());
  ExpectWarmPassesDoNotAllocate("stand", &planner, cost.get(), &sim);
}

TEST(PlanningHotPath, SamplingPushDoesNotAllocateOnceWarm) {
  sim_server::Simulation sim(model::LoadModel(model::ResolveScene("push")));
  sim.Reset({.episode_id = 1, .seed = 0, .noise = 0.01});
  const auto cost = costs::MakeTaskCost(sim.model(), "push", "shaped");
  sampling::SamplingPlanner planner(sim.model(), sampling::SamplingSettings{});
  ExpectWarmPassesDoNotAllocate("push", &planner, cost.get(), &sim);
}

}  // namespace
}  // namespace hbmpc::mpc_server
