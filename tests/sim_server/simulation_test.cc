// The physics core of sim_server, without a bus: resets, plan adoption, fallbacks, divergence.

#include "sim_server/simulation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "disturbances/schedule.h"
#include "model/fingerprint.h"
#include "model/model.h"
#include "plan/plan_message.h"
#include "plant/plant.h"

namespace hbmpc::sim_server {
namespace {

using hbmpc_msgs::plan_t;

Simulation MakeSim(const std::string& scene = "stand") {
  return Simulation(model::LoadModel(model::ResolveScene(scene)));
}

// A zero-order plan holding `action` on [t0, t0 + duration].
plan_t HoldPlan(const Simulation& sim, const std::vector<double>& action, double t0,
                double duration, int64_t seq, int64_t answers) {
  plan::Plan p;
  p.interpolation = plan::Interpolation::kZero;
  p.nu = sim.model()->nu;
  p.times = {t0, t0 + duration};
  p.actions = action;
  p.actions.insert(p.actions.end(), action.begin(), action.end());
  plan_t msg{};
  plan::ToMessage(p, &msg);
  msg.seq = seq;
  msg.answers_state_seq = answers;
  msg.model_fingerprint = sim.fingerprint();
  msg.episode_id = sim.episode_id();
  msg.planner = "test";
  return msg;
}

std::vector<double> KeyPosture(const mjModel* m) {
  std::vector<double> posture(m->nu);
  for (int i = 0; i < m->nu; ++i)
    posture[i] = m->key_qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]];
  return posture;
}

TEST(Simulation, ResetIsSeededAndWithinTheNoise) {
  Simulation a = MakeSim(), b = MakeSim(), c = MakeSim();
  a.Reset({.episode_id = 1, .seed = 11, .noise = 0.01});
  b.Reset({.episode_id = 1, .seed = 11, .noise = 0.01});
  c.Reset({.episode_id = 1, .seed = 12, .noise = 0.01});
  const mjModel* m = a.model();
  EXPECT_EQ(std::memcmp(a.data()->qpos, b.data()->qpos, sizeof(double) * m->nq), 0);
  EXPECT_NE(std::memcmp(a.data()->qpos, c.data()->qpos, sizeof(double) * m->nq), 0);
  double largest = 0;
  for (int i = 0; i < m->nq; ++i) {
    const double offset = a.data()->qpos[i] - m->key_qpos[i];
    EXPECT_LE(std::abs(offset), 0.01) << "qpos[" << i << "]";
    largest = std::max(largest, std::abs(offset));
  }
  EXPECT_GT(largest, 0.005);  // 26 draws of U(-0.01, 0.01): the noise is really there
  for (int i = 0; i < m->nv; ++i) EXPECT_EQ(a.data()->qvel[i], 0.0);
  EXPECT_EQ(a.physics_step(), 0);
  EXPECT_EQ(a.control_source(), ControlSource::kIdle);
}

TEST(Simulation, HoldsTheResetPostureUntilAPlanArrives) {
  Simulation sim = MakeSim();
  sim.Reset({.episode_id = 1, .seed = 3, .noise = 0.01});
  const mjModel* m = sim.model();
  std::vector<double> joint_angles(m->nu);
  for (int i = 0; i < m->nu; ++i) {
    joint_angles[i] = sim.data()->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]];
  }
  ASSERT_TRUE(sim.Step());
  EXPECT_EQ(sim.control_source(), ControlSource::kHoldNoPlan);
  for (int i = 0; i < m->nu; ++i) EXPECT_DOUBLE_EQ(sim.data()->ctrl[i], joint_angles[i]);
  EXPECT_EQ(sim.physics_step(), 1);
}

TEST(Simulation, AppliesAPlanThenHoldsItsLastControlsWhenItRunsOut) {
  Simulation sim = MakeSim();
  sim.Reset({.episode_id = 4, .seed = 3, .noise = 0.01});
  std::vector<double> action = KeyPosture(sim.model());
  action[0] = 0.2;  // left hip yaw: distinguishable from the reset posture
  const PlanDecision decision = sim.OfferPlan(HoldPlan(sim, action, 0.0, 0.01, 0, 0));
  ASSERT_TRUE(decision.accepted) << decision.reason << ": " << decision.detail;
  for (int k = 0; k < 5; ++k) {  // t = 0 .. 0.008: inside the plan
    ASSERT_TRUE(sim.Step());
    EXPECT_EQ(sim.control_source(), ControlSource::kPlan);
    EXPECT_EQ(sim.applied_plan_seq(), 0);
  }
  EXPECT_EQ(sim.data()->ctrl[0], 0.2);
  ASSERT_TRUE(sim.Step());  // t = 0.010: the last knot, still valid
  EXPECT_EQ(sim.control_source(), ControlSource::kPlan);
  ASSERT_TRUE(sim.Step());  // t = 0.012: past it
  EXPECT_EQ(sim.control_source(), ControlSource::kHoldPlanExpired);
  EXPECT_EQ(sim.data()->ctrl[0], 0.2);
}

// A plan with feedback at its first two knots only (what iLQG sends: gains for the knots the sim
// is expected to reach) that outlives them is still applied, feed-forward to its last knot, and
// the sim says so (past_feedback, counted in sim_summary.json).
TEST(Simulation, PlanOutlivingItsFeedbackKnotsRunsFeedForwardToItsEnd) {
  Simulation sim = MakeSim();
  sim.Reset({.episode_id = 4, .seed = 3, .noise = 0.01});
  const mjModel* m = sim.model();
  const std::vector<double> action = KeyPosture(m);
  plan::Plan p;
  p.interpolation = plan::Interpolation::kZero;
  p.nu = m->nu;
  p.times = {0.0, 0.004, 0.010};
  for (int k = 0; k < 3; ++k) p.actions.insert(p.actions.end(), action.begin(), action.end());
  p.num_feedback_knots = 2;
  p.nq = m->nq;
  p.nv = m->nv;
  p.na = m->na;
  // The reference is the home keyframe; a gain of 1 on the deviation of actuator 0's joint shows
  // the feedback in ctrl[0].
  const int ndx = 2 * m->nv + m->na;
  const int joint = m->actuator_trnid[0];
  for (int k = 0; k < 2; ++k) {
    p.qpos_ref.insert(p.qpos_ref.end(), m->key_qpos, m->key_qpos + m->nq);
    p.qvel_ref.insert(p.qvel_ref.end(), m->nv, 0.0);
    std::vector<double> gains(static_cast<size_t>(m->nu) * ndx, 0.0);
    gains[m->jnt_dofadr[joint]] = 1.0;
    p.gains.insert(p.gains.end(), gains.begin(), gains.end());
  }
  plan_t msg{};
  plan::ToMessage(p, &msg);
  msg.model_fingerprint = sim.fingerprint();
  msg.episode_id = sim.episode_id();
  msg.planner = "test";
  const PlanDecision decision = sim.OfferPlan(msg);
  ASSERT_TRUE(decision.accepted) << decision.reason << ": " << decision.detail;
  const int hinge_adr = m->jnt_qposadr[joint];
  for (int k = 0; k <= 5; ++k) {  // t = 0 .. 0.010, the plan's last knot
    const double t = sim.time();
    const double deviation = sim.data()->qpos[hinge_adr] - m->key_qpos[hinge_adr];
    ASSERT_TRUE(sim.Step());
    EXPECT_EQ(sim.control_source(), ControlSource::kPlan) << "t = " << t;
    const bool inside = t <= 0.004 + 1e-12;
    EXPECT_EQ(sim.past_feedback(), !inside) << "t = " << t;
    const double expected = action[0] + (inside ? deviation : 0.0);
    EXPECT_NEAR(sim.data()->ctrl[0], expected, 1e-12) << "t = " << t;
    if (k == 0) {
      EXPECT_NE(deviation, 0.0) << "the reset noise has to move the hinge";
    }
  }
  ASSERT_TRUE(sim.Step());  // t = 0.012: past the last knot
  EXPECT_EQ(sim.control_source(), ControlSource::kHoldPlanExpired);
}

TEST(Simulation, RejectsStaleDuplicateForeignAndInvalidPlans) {
  Simulation sim = MakeSim();
  sim.Reset({.episode_id = 2, .seed = 1, .noise = 0.0});
  const std::vector<double> action = KeyPosture(sim.model());
  ASSERT_TRUE(sim.OfferPlan(HoldPlan(sim, action, 0, 1, /*seq=*/5, /*answers=*/10)).accepted);

  EXPECT_EQ(sim.OfferPlan(HoldPlan(sim, action, 0, 1, 6, 9)).reason, "stale");
  EXPECT_EQ(sim.OfferPlan(HoldPlan(sim, action, 0, 1, 5, 10)).reason, "duplicate");
  EXPECT_TRUE(sim.OfferPlan(HoldPlan(sim, action, 0, 1, 6, 10)).accepted);  // newer, same state

  plan_t foreign = HoldPlan(sim, action, 0, 1, 7, 11);
  foreign.episode_id = 3;
  EXPECT_EQ(sim.OfferPlan(foreign).reason, "other_episode");
  plan_t wrong_model = HoldPlan(sim, action, 0, 1, 7, 11);
  wrong_model.model_fingerprint ^= 1;
  EXPECT_EQ(sim.OfferPlan(wrong_model).reason, "wrong_model");
  plan_t nan_action = HoldPlan(sim, action, 0, 1, 7, 11);
  nan_action.actions[0][2] = std::nan("");
  EXPECT_EQ(sim.OfferPlan(nan_action).reason, "non_finite");
  EXPECT_EQ(sim.applied_plan_seq(), -1);  // nothing stepped yet
  EXPECT_EQ(sim.plan_answers_state_seq(), 10);
}

std::string last_warning;
void CaptureWarning(const char* message) { last_warning = message; }

TEST(Simulation, ReportsADivergedStateAndStopsStepping) {
  // MuJoCo's own handler would print and write MUJOCO_LOG.TXT into the working directory.
  mju_user_warning = CaptureWarning;
  Simulation sim = MakeSim();
  sim.Reset({.episode_id = 1, .seed = 1, .noise = 0.0});
  ASSERT_TRUE(sim.Step());
  EXPECT_FALSE(sim.diverged());
  const_cast<mjData*>(sim.data())->qvel[7] = std::numeric_limits<double>::infinity();
  sim.Step();
  EXPECT_TRUE(sim.diverged());
  EXPECT_FALSE(sim.divergence_reason().empty());
  EXPECT_NE(last_warning.find("QVEL"), std::string::npos) << last_warning;
  mju_user_warning = nullptr;
  const int64_t step = sim.physics_step();
  EXPECT_FALSE(sim.Step());
  EXPECT_EQ(sim.physics_step(), step);
  hbmpc_msgs::robot_state_t state{};
  sim.FillState(&state);
  EXPECT_TRUE(state.diverged);
}

TEST(Simulation, TargetMarkerOnlyWhereTheSceneHasOne) {
  Simulation stand = MakeSim("stand");
  EXPECT_FALSE(stand.has_target());
  EXPECT_THROW(stand.SetTarget({0.8, 0.1, 1.0}), std::runtime_error);
  Simulation push = MakeSim("push");
  ASSERT_TRUE(push.has_target());
  push.Reset({.episode_id = 1, .seed = 1, .noise = 0.01, .target = std::array{0.9, -0.3, 1.0}});
  EXPECT_EQ(push.data()->mocap_pos[0], 0.9);
  EXPECT_EQ(push.data()->mocap_pos[1], -0.3);
  push.SetTarget({0.75, 0.4, 1.0});
  EXPECT_EQ(push.data()->mocap_pos[1], 0.4);
}

TEST(Simulation, StateMessageCarriesTheStepsData) {
  Simulation sim = MakeSim("push");
  sim.Reset({.episode_id = 9, .seed = 2, .noise = 0.01});
  for (int i = 0; i < 7; ++i) sim.Step();
  hbmpc_msgs::robot_state_t s{};
  sim.FillState(&s);
  const mjModel* m = sim.model();
  const mjData* d = sim.data();
  EXPECT_EQ(s.episode_id, 9);
  EXPECT_EQ(s.physics_step, 7);
  EXPECT_EQ(s.utime, std::llround(d->time * 1e6));
  EXPECT_EQ(s.utime, 14000);
  EXPECT_EQ(s.model_fingerprint, sim.fingerprint());
  ASSERT_EQ(s.nq, m->nq);
  ASSERT_EQ(s.nsensordata, m->nsensordata);
  ASSERT_EQ(s.nmocap, 1);
  EXPECT_EQ(std::memcmp(s.qpos.data(), d->qpos, sizeof(double) * m->nq), 0);
  EXPECT_EQ(std::memcmp(s.sensordata.data(), d->sensordata, sizeof(double) * m->nsensordata), 0);
  EXPECT_EQ(s.control_source, int8_t{hbmpc_msgs::robot_state_t::CONTROL_HOLD_NO_PLAN});
  EXPECT_EQ(s.applied_plan_seq, -1);
}

TEST(Simulation, TwoSimulationsUnderTheSamePlanStayBitIdentical) {
  Simulation a = MakeSim(), b = MakeSim();
  for (Simulation* sim : {&a, &b}) {
    sim->Reset({.episode_id = 1, .seed = 5, .noise = 0.01});
    std::vector<double> action = KeyPosture(sim->model());
    action[11] = 0.5;  // left shoulder pitch
    ASSERT_TRUE(sim->OfferPlan(HoldPlan(*sim, action, 0, 1, 0, 0)).accepted);
    for (int i = 0; i < 300; ++i) sim->Step();
  }
  EXPECT_EQ(std::memcmp(a.data()->qpos, b.data()->qpos, sizeof(double) * a.model()->nq), 0);
  EXPECT_EQ(std::memcmp(a.data()->qvel, b.data()->qvel, sizeof(double) * a.model()->nv), 0);
}

// The sim's model against the shipped scene, buffer and options: every compiled number.
bool SameModel(const mjModel* a, const mjModel* b) {
  return a->nbuffer == b->nbuffer && std::memcmp(a->buffer, b->buffer, a->nbuffer) == 0 &&
         std::memcmp(&a->opt, &b->opt, sizeof(mjOption)) == 0;
}

int Body(const mjModel* m, const char* name) { return mj_name2id(m, mjOBJ_BODY, name); }

// A robot geom that collides (the left foot's first colliding geom).
int RobotFootGeom(const mjModel* m) {
  const int foot = Body(m, "left_ankle_link");
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == foot && (m->geom_contype[g] || m->geom_conaffinity[g])) return g;
  }
  return -1;
}

TEST(Simulation, APlantChangesTheSimsModelAtTheResetAndLeavesThePlannersInterface) {
  Simulation sim = MakeSim();
  const mjModel* m = sim.model();
  const int torso = Body(m, "torso_link");
  const int geom = RobotFootGeom(m);
  ASSERT_GE(geom, 0);
  const double shipped_mass = m->body_mass[torso];
  const double shipped_friction = m->geom_friction[3 * geom];
  ASSERT_EQ(shipped_friction, 1.0);  // MuJoCo's default: the H1 sets none
  const int64_t fingerprint = sim.fingerprint();
  plant::PlantSpec spec;
  spec.friction = 0.5;
  spec.payload = plant::Payload{"torso_link", 5.0, {0, 0, 0}};
  sim.SetPlant(spec, {});
  EXPECT_TRUE(SameModel(sim.model(), sim.shipped_model())) << "the plant waits for the reset";

  sim.Reset({.episode_id = 1, .seed = 3, .noise = 0.01});
  EXPECT_EQ(sim.model(), m) << "the model keeps its address (the evaluator holds it)";
  EXPECT_DOUBLE_EQ(m->body_mass[torso], shipped_mass + 5.0);
  EXPECT_EQ(m->geom_friction[3 * geom], 0.5);
  EXPECT_EQ(sim.shipped_model()->body_mass[torso], shipped_mass);
  EXPECT_EQ(sim.shipped_model()->geom_friction[3 * geom], shipped_friction);
  EXPECT_EQ(plant::Describe(sim.plant()), plant::Describe(spec));
  EXPECT_EQ(sim.fingerprint(), fingerprint);
  EXPECT_EQ(model::InterfaceFingerprint(m), fingerprint);
  // A plan made for the shipped scene applies.
  const PlanDecision decision = sim.OfferPlan(HoldPlan(sim, KeyPosture(m), 0.0, 0.1, 0, 0));
  ASSERT_TRUE(decision.accepted) << decision.reason << ": " << decision.detail;
  ASSERT_TRUE(sim.Step());
  EXPECT_EQ(sim.control_source(), ControlSource::kPlan);

  // A later episode without a plant is the shipped scene again, to the last bit.
  sim.SetPlant({}, {});
  sim.Reset({.episode_id = 2, .seed = 3, .noise = 0.01});
  EXPECT_TRUE(SameModel(m, sim.shipped_model()));
  EXPECT_EQ(m->body_mass[torso], shipped_mass);
  EXPECT_TRUE(sim.plant().IsDefault());
}

TEST(Simulation, APlantEpisodeFromTheShippedSceneEachTimeAndADrawPerSeed) {
  Simulation sim = MakeSim();
  const mjModel* m = sim.model();
  const int geom = RobotFootGeom(m);
  const int torso = Body(m, "torso_link");
  const double shipped_mass = m->body_mass[torso];
  plant::PlantSpec fixed;
  fixed.payload = plant::Payload{"torso_link", 2.0, {0, 0, 0}};
  plant::PlantRandomization ranges;
  ranges.friction = plant::Range{0.4, 0.8};
  sim.SetPlant(fixed, ranges);
  std::vector<double> frictions;
  for (uint64_t seed : {5u, 6u, 5u}) {
    sim.Reset({.episode_id = static_cast<int64_t>(seed), .seed = seed, .noise = 0.01});
    const plant::PlantSpec expected = plant::Draw(ranges, seed, fixed);
    EXPECT_EQ(plant::Describe(sim.plant()), plant::Describe(expected));
    EXPECT_EQ(m->geom_friction[3 * geom], *expected.friction);
    // Applied to the shipped scene, not on top of the last episode's: 2 kg once, not twice.
    EXPECT_DOUBLE_EQ(m->body_mass[torso], shipped_mass + 2.0);
    frictions.push_back(m->geom_friction[3 * geom]);
  }
  EXPECT_NE(frictions[0], frictions[1]);
  EXPECT_EQ(frictions[0], frictions[2]);
  EXPECT_GE(frictions[1], 0.4);
  EXPECT_LT(frictions[1], 0.8);
}

TEST(Simulation, APlantStepsOtherwiseAndNoPlantStepsBitForBitAsBefore) {
  Simulation plain = MakeSim(), defaulted = MakeSim(), heavy = MakeSim();
  defaulted.SetPlant({}, {});  // a plant of defaults is no plant
  plant::PlantSpec spec;
  spec.payload = plant::Payload{"torso_link", 5.0, {0.1, 0, 0}};
  heavy.SetPlant(spec, {});
  for (Simulation* sim : {&plain, &defaulted, &heavy}) {
    sim->Reset({.episode_id = 1, .seed = 9, .noise = 0.01});
    for (int k = 0; k < 100; ++k) ASSERT_TRUE(sim->Step());
  }
  const int nq = plain.model()->nq;
  EXPECT_EQ(std::memcmp(plain.data()->qpos, defaulted.data()->qpos, sizeof(double) * nq), 0);
  EXPECT_NE(std::memcmp(plain.data()->qpos, heavy.data()->qpos, sizeof(double) * nq), 0);
}

TEST(Simulation, APlantThatDoesNotFitTheSceneIsRefusedNamingTheKey) {
  Simulation sim = MakeSim();
  plant::PlantSpec box;
  box.payload = plant::Payload{"box", 1.0, {0, 0, 0}};
  try {
    sim.SetPlant(box, {});
    FAIL() << "a payload on a body that is not the robot's was accepted";
  } catch (const plant::PlantError& e) {
    EXPECT_EQ(
        std::string(e.what()).rfind("plant.payload.body: 'box' is not a body of the robot", 0), 0u)
        << e.what();
  }
  plant::PlantRandomization ranges;
  ranges.payload_body = "head";
  ranges.payload_mass = plant::Range{0, 1};
  try {
    sim.SetPlant({}, ranges);
    FAIL() << "a payload range on a body the scene lacks was accepted";
  } catch (const plant::PlantError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("plant_randomization.payload.body: 'head'", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(sim.has_plant()) << "a refused plant is not kept";
}

// Disturbances: the episode's schedule from the reset's seed, applied at the physics step it
// names and announced there; none without a spec, and the same physics to the last bit.
TEST(Simulation, AppliesTheEpisodesDisturbancesAtTheirStepsAndNothingWithout) {
  disturbances::DisturbanceSpec spec;
  spec.pushes.push_back({.at = 0.01, .body = "pelvis", .force = {0, 200, 0}, .duration = 0.004});
  Simulation pushed = MakeSim();
  Simulation nominal = MakeSim();
  pushed.SetDisturbances(spec);
  EXPECT_TRUE(pushed.has_disturbances());
  EXPECT_FALSE(nominal.has_disturbances());
  const ResetRequest reset{.episode_id = 1, .seed = 5, .noise = 0.01};
  pushed.Reset(reset);
  nominal.Reset(reset);
  const int pelvis = Body(pushed.model(), "pelvis");
  std::vector<int64_t> started_at;
  for (int k = 0; k < 10; ++k) {
    ASSERT_TRUE(pushed.Step());
    ASSERT_TRUE(nominal.Step());
    for (const auto& d : pushed.started_disturbances()) started_at.push_back(d.start_step);
    // 0.01 s is step 5; 0.004 s is two steps of 2 ms.
    const bool acting = k == 5 || k == 6;
    EXPECT_EQ(pushed.data()->xfrc_applied[6 * pelvis + 1], acting ? 200.0 : 0.0) << k;
    EXPECT_TRUE(nominal.started_disturbances().empty());
    if (k < 5) {
      EXPECT_EQ(std::memcmp(pushed.data()->qvel, nominal.data()->qvel,
                            sizeof(mjtNum) * pushed.model()->nv),
                0)
          << "identical before the push, step " << k;
    }
  }
  EXPECT_EQ(started_at, (std::vector<int64_t>{5}));
  EXPECT_GT(pushed.data()->qvel[1], nominal.data()->qvel[1]) << "pushed along +y";
  // A body the scene lacks is refused, naming the key, and not kept.
  disturbances::DisturbanceSpec bad;
  bad.pushes.push_back({.at = 1, .body = "tail", .force = {1, 0, 0}});
  try {
    nominal.SetDisturbances(bad);
    FAIL() << "a push on a body the scene lacks was accepted";
  } catch (const disturbances::DisturbanceError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("pushes[0].body: 'tail' is not a body", 0), 0u)
        << e.what();
  }
  EXPECT_FALSE(nominal.has_disturbances());
}

}  // namespace
}  // namespace hbmpc::sim_server
