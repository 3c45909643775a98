// The realtime planner's latency compensation: its delay estimate, and that its prediction is what
// the sim itself does under the same plan.

#include "mpc_server/latency_compensator.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "mpc_server/state_message.h"
#include "plan/plan_message.h"
#include "sim_server/simulation.h"

namespace hbmpc::mpc_server {
namespace {

model::ModelPtr StandModel() { return model::LoadModel(model::ResolveScene("stand")); }

TEST(LatencyCompensator, DelayEstimateSmoothsPlausibleDelaysAndIgnoresTheRest) {
  const model::ModelPtr m = StandModel();  // 2 ms physics step
  LatencyCompensator c(m.get(), {.smoothing = 0.5, .max_delay_s = 0.1});
  EXPECT_EQ(c.PredictedSteps(), 0);  // nothing measured: plan from the state as received
  c.ObserveDelay(1.0, 1.030);        // the first delay is taken as it is
  EXPECT_NEAR(c.delay_estimate(), 0.030, 1e-12);
  EXPECT_EQ(c.PredictedSteps(), 15);
  c.ObserveDelay(2.0, 2.010);  // then halfway towards each new one
  EXPECT_NEAR(c.delay_estimate(), 0.020, 1e-12);
  EXPECT_EQ(c.PredictedSteps(), 10);
  c.ObserveDelay(3.0, 3.0);  // no progress (the sim paused)
  c.ObserveDelay(3.0, 2.9);  // a state from before (a new episode)
  c.ObserveDelay(3.0, 3.5);  // a stall, not latency
  c.ObserveDelay(3.0, NAN);
  EXPECT_NEAR(c.delay_estimate(), 0.020, 1e-12);
  c.ObserveDelay(4.0, 4.0169);  // 8.45 steps: whole steps only
  EXPECT_NEAR(c.delay_estimate(), 0.01845, 1e-12);
  EXPECT_EQ(c.PredictedSteps(), 9);
  c.Reset();
  EXPECT_EQ(c.PredictedSteps(), 0);
}

TEST(LatencyCompensator, AKnownDelayIsPredictedFromTheStartAndNotReestimated) {
  // The lockstep sim's --plan-delay-steps: the planner knows the delay instead of measuring it.
  const model::ModelPtr m = StandModel();
  LatencyCompensator c(m.get(), {.fixed_delay_steps = 11});
  EXPECT_EQ(c.PredictedSteps(), 11);
  c.ObserveDelay(1.0, 1.030);
  EXPECT_EQ(c.PredictedSteps(), 11);
  c.Reset();
  EXPECT_EQ(c.PredictedSteps(), 11);
}

// A three-knot linear plan from the sim's current time with feedback on every state coordinate,
// so that the prediction must reproduce both the interpolation and the feedback.
plan::Plan FeedbackPlan(const mjModel* m, const mjData* d, uint64_t seed = 5) {
  plan::Plan p;
  p.interpolation = plan::Interpolation::kLinear;
  p.nu = m->nu;
  p.times = {d->time, d->time + 0.05, d->time + 0.1};
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> offset(-0.1, 0.1), gain(-2.0, 0.0);
  for (int k = 0; k < 3; ++k) {
    for (int u = 0; u < m->nu; ++u) {
      p.actions.push_back(d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * u]]] + offset(rng));
    }
  }
  p.num_feedback_knots = 3;
  p.nq = m->nq;
  p.nv = m->nv;
  p.na = m->na;
  const int ndx = p.Ndx();
  for (int k = 0; k < 3; ++k) {
    p.qpos_ref.insert(p.qpos_ref.end(), d->qpos, d->qpos + m->nq);
    p.qvel_ref.insert(p.qvel_ref.end(), m->nv, 0.0);
    for (int i = 0; i < m->nu * ndx; ++i) p.gains.push_back(gain(rng));
  }
  return p;
}

TEST(LatencyCompensator, PredictsWhatTheSimDoesUnderTheSamePlan) {
  sim_server::Simulation sim(StandModel());
  sim.Reset({.episode_id = 1, .seed = 3, .noise = 0.01});
  const mjModel* m = sim.model();
  const plan::Plan plan = FeedbackPlan(m, sim.data());
  hbmpc_msgs::plan_t msg{};
  plan::ToMessage(plan, &msg);
  msg.seq = 1;
  msg.answers_state_seq = 0;
  msg.model_fingerprint = sim.fingerprint();
  msg.episode_id = 1;
  msg.planner = "test";
  ASSERT_TRUE(sim.OfferPlan(msg).accepted);
  for (int i = 0; i < 5; ++i) sim.Step();  // the sim is mid-plan when it publishes the state

  hbmpc_msgs::robot_state_t state_msg{};
  sim.FillState(&state_msg);
  PlannerState state;
  FromStateMessage(state_msg, &state);
  const PlannerState received = state;

  LatencyCompensator c(m);
  c.SetAppliedPlan(plan, state.time);
  c.ObserveDelay(0.0, 0.024);  // 12 physics steps
  ASSERT_EQ(c.Predict(&state), 12);
  for (int i = 0; i < 12; ++i) sim.Step();

  const mjData* d = sim.data();
  EXPECT_NEAR(state.time, d->time, 1e-12);
  double moved = 0;
  for (int i = 0; i < m->nq; ++i) {
    // Equal up to the constraint solver's warm start, which the sim carries from earlier steps
    // (its tolerance-level differences grow over 12 steps of stiff feedback to ~1e-5 rad/s).
    EXPECT_NEAR(state.qpos[i], d->qpos[i], 1e-6) << "qpos[" << i << "]";
    moved = std::max(moved, std::abs(state.qpos[i] - received.qpos[i]));
  }
  for (int i = 0; i < m->nv; ++i)
    EXPECT_NEAR(state.qvel[i], d->qvel[i], 2e-4) << "qvel[" << i << "]";
  for (int u = 0; u < m->nu; ++u)
    EXPECT_NEAR(state.ctrl[u], d->ctrl[u], 2e-4) << "ctrl[" << u << "]";
  EXPECT_GT(moved, 1e-2);  // the prediction really moved the state, by far more than that
}

hbmpc_msgs::plan_t PlanMessage(const plan::Plan& plan, const sim_server::Simulation& sim,
                               int64_t seq) {
  hbmpc_msgs::plan_t msg{};
  plan::ToMessage(plan, &msg);
  msg.seq = seq;
  msg.answers_state_seq = 0;
  msg.model_fingerprint = sim.fingerprint();
  msg.episode_id = 1;
  msg.planner = "test";
  return msg;
}

TEST(LatencyCompensator, BeforeTheNewPlansTakeoverThePredictionRunsThePlanBefore) {
  // A lockstep sim holding plans back: A still runs for 3 steps, then B takes over.
  sim_server::Simulation sim(StandModel());
  sim.Reset({.episode_id = 1, .seed = 3, .noise = 0.01});
  const mjModel* m = sim.model();
  const plan::Plan a = FeedbackPlan(m, sim.data(), 5), b = FeedbackPlan(m, sim.data(), 6);
  hbmpc_msgs::robot_state_t state_msg{};
  sim.FillState(&state_msg);
  PlannerState received;
  FromStateMessage(state_msg, &received);
  ASSERT_TRUE(sim.OfferPlan(PlanMessage(a, sim, 1)).accepted);
  for (int i = 0; i < 3; ++i) sim.Step();
  ASSERT_TRUE(sim.OfferPlan(PlanMessage(b, sim, 2)).accepted);
  for (int i = 0; i < 5; ++i) sim.Step();

  LatencyCompensator c(m, {.fixed_delay_steps = 8});
  // B answers a state 5 steps before the received one, so with the 8-step delay it takes over 3
  // steps into the prediction.
  const double dt = m->opt.timestep;
  c.SetAppliedPlan(a, received.time - 15 * dt);
  c.SetAppliedPlan(b, received.time - 5 * dt);
  PlannerState state = received;
  ASSERT_EQ(c.Predict(&state), 8);
  const mjData* d = sim.data();
  EXPECT_NEAR(state.time, d->time, 1e-12);
  for (int i = 0; i < m->nq; ++i)
    EXPECT_NEAR(state.qpos[i], d->qpos[i], 1e-6) << "qpos[" << i << "]";
  for (int u = 0; u < m->nu; ++u)
    EXPECT_NEAR(state.ctrl[u], d->ctrl[u], 2e-4) << "ctrl[" << u << "]";

  // B from the start instead is another trajectory, by far more than those tolerances.
  LatencyCompensator at_once(m, {.fixed_delay_steps = 8});
  at_once.SetAppliedPlan(a, received.time - 18 * dt);
  at_once.SetAppliedPlan(b, received.time - 8 * dt);
  PlannerState wrong = received;
  ASSERT_EQ(at_once.Predict(&wrong), 8);
  double differs = 0;
  for (int i = 0; i < m->nq; ++i) differs = std::max(differs, std::abs(wrong.qpos[i] - d->qpos[i]));
  EXPECT_GT(differs, 1e-4);
}

TEST(LatencyCompensator, LeavesTheStateAloneWithoutAPlanOrPastItsEnd) {
  sim_server::Simulation sim(StandModel());
  sim.Reset({.episode_id = 1, .seed = 3, .noise = 0.01});
  const mjModel* m = sim.model();
  hbmpc_msgs::robot_state_t state_msg{};
  sim.FillState(&state_msg);
  PlannerState state;
  FromStateMessage(state_msg, &state);

  LatencyCompensator c(m);
  c.ObserveDelay(0.0, 0.02);
  PlannerState unchanged = state;
  EXPECT_EQ(c.Predict(&unchanged), 0);  // no plan yet
  EXPECT_EQ(unchanged.qpos, state.qpos);

  // A plan that ends 4 steps after the state: the prediction stops where the sim would fall back.
  plan::Plan plan = FeedbackPlan(m, sim.data());
  plan.times = {state.time - 0.1, state.time - 0.05, state.time + 0.008};
  c.SetAppliedPlan(plan, state.time);
  PlannerState partial = state;
  EXPECT_EQ(c.Predict(&partial), 5);  // steps at t, t+2, t+4, t+6 and t+8 ms (the last knot)
  EXPECT_NEAR(partial.time, state.time + 0.010, 1e-12);
}

}  // namespace
}  // namespace hbmpc::mpc_server
