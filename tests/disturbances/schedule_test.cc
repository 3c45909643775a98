// disturbances/schedule.h: impulses exact over whole physics steps, random pushes within their
// intervals and horizontal, kicks exact, everything reproducible per seed, bad values named.

#include "disturbances/schedule.h"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <cmath>
#include <string>
#include <vector>

#include "model/model.h"
#include "tests/plan/test_models.h"

namespace hbmpc::disturbances {
namespace {

// One free 2 kg body in zero gravity with nothing to touch: its velocity is the impulse / 2.
model::ModelPtr FreeBody() {
  plan::testing::ModelPtr m = plan::testing::LoadXmlString(R"(
<mujoco>
  <option timestep="0.002" gravity="0 0 0"/>
  <worldbody>
    <body name="pelvis" pos="0 0 1">
      <freejoint/>
      <inertial pos="0.1 0 0" mass="2" diaginertia="0.1 0.1 0.1"/>
    </body>
    <body name="fixed" pos="1 0 0"/>
  </worldbody>
</mujoco>)");
  return model::ModelPtr(m.release());
}

// The H1 of the stand scene, 2 m up, gravity off: no contact, no external force but the push.
struct FloatingH1 {
  FloatingH1() : m(model::LoadModel(model::ResolveScene("stand"))) {
    m->opt.gravity[2] = 0.0;
    d = model::MakeData(m.get());
    mj_resetDataKeyframe(m.get(), d.get(), 0);
    d->qpos[2] = 3.0;
    mj_forward(m.get(), d.get());
  }
  // Whole-robot COM velocity (m/s, world).
  std::array<double, 3> ComVelocity() {
    mj_subtreeVel(m.get(), d.get());
    const int pelvis = model::RequireId(m.get(), mjOBJ_BODY, "pelvis");
    return {d->subtree_linvel[3 * pelvis], d->subtree_linvel[3 * pelvis + 1],
            d->subtree_linvel[3 * pelvis + 2]};
  }
  model::ModelPtr m;
  model::DataPtr d;
};

template <class F>
void ExpectError(F f, const std::vector<std::string>& parts) {
  try {
    f();
    ADD_FAILURE() << "no DisturbanceError; wanted one containing " << parts.front();
  } catch (const DisturbanceError& e) {
    const std::string what = e.what();
    for (const std::string& part : parts) {
      EXPECT_NE(what.find(part), std::string::npos) << "'" << part << "' not in: " << what;
    }
  }
}

TEST(Steps, StartsAndDurationsAreWholePhysicsSteps) {
  EXPECT_EQ(StepAt(0.0, 0.002), 0);
  EXPECT_EQ(StepAt(6.0, 0.002), 3000);
  EXPECT_EQ(StepAt(0.3, 0.002), 150);
  EXPECT_EQ(StepAt(0.0011, 0.002), 1);  // the first step that starts at or after t
  EXPECT_EQ(StepAt(0.0021, 0.002), 2);
  EXPECT_EQ(StepsFor(0.1, 0.002), 50);
  EXPECT_EQ(StepsFor(0.0051, 0.002), 3);
  EXPECT_EQ(StepsFor(0.0049, 0.002), 2);
  EXPECT_EQ(StepsFor(0.0001, 0.002), 1);  // never less than one step
}

TEST(Schedule, ScheduledPushGivesExactlyItsImpulse) {
  model::ModelPtr m = FreeBody();
  model::DataPtr d = model::MakeData(m.get());
  DisturbanceSpec spec;
  // 0.0051 s is 2.55 steps: it acts for 3 steps at 150 * 0.0051 / 0.006 = 127.5 N.
  spec.pushes.push_back({0.01, "pelvis", {0.0, 150.0, 0.0}, 0.0051});
  const Schedule schedule(spec, 0, m.get());
  for (int64_t step = 0; step < 20; ++step) {
    const StepEffects e = schedule.Apply(step, d.get());
    const bool active = step >= 5 && step < 8;
    EXPECT_NEAR(d->xfrc_applied[6 * 1 + 1], active ? 127.5 : 0.0, 1e-12) << step;
    EXPECT_EQ(e.started.size(), step == 5 ? 1u : 0u) << step;
    mj_step(m.get(), d.get());
  }
  EXPECT_NEAR(d->qvel[1], 150.0 * 0.0051 / 2.0, 1e-14);
  EXPECT_NEAR(d->qvel[0], 0.0, 1e-15);
  // At the COM: no torque, no spin.
  EXPECT_NEAR(d->qvel[3] * d->qvel[3] + d->qvel[4] * d->qvel[4] + d->qvel[5] * d->qvel[5], 0,
              1e-24);
  const Disturbance p = schedule.StartingBetween(0, 100).at(0);
  EXPECT_EQ(p.start_step, 5);
  EXPECT_EQ(p.num_steps, 3);
  EXPECT_NEAR(p.duration, 0.006, 1e-15);
  EXPECT_NEAR(p.impulse, 150.0 * 0.0051, 1e-12);
  EXPECT_EQ(d->xfrc_applied[6 * 2 + 1], 0.0);  // a body nobody pushes
}

TEST(Schedule, RandomPushOnTheH1MovesItsComByImpulseOverMass) {
  FloatingH1 h1;
  DisturbanceSpec spec;
  spec.random_pushes = RandomPushes{{0.2, 0.2}, 20.0, 0.1, "pelvis", 0.0};
  const Schedule schedule(spec, 7, h1.m.get());
  const std::array<double, 3> v0 = h1.ComVelocity();
  for (int64_t step = 0; step < 100 + 50 + 5; ++step) {
    schedule.Apply(step, h1.d.get());
    mj_step(h1.m.get(), h1.d.get());
  }
  const Disturbance push = schedule.StartingBetween(0, 155).at(0);
  ASSERT_EQ(push.start_step, 100);
  ASSERT_EQ(push.num_steps, 50);
  const std::array<double, 3> v1 = h1.ComVelocity();
  const double mass = h1.m->body_subtreemass[1];
  EXPECT_NEAR(mass, 51.6499, 1e-4);
  // Not to 1e-14 as on one rigid body: the joints move during the 0.1 s, and semi-implicit Euler
  // conserves M(q) qvel of each step's own q only; the drift is about 1e-5 m/s.
  for (int k = 0; k < 3; ++k) {
    EXPECT_NEAR(v1[k] - v0[k], push.force[k] * push.duration / mass, 5e-5) << k;
  }
  // lab-conditions.md: 20 N s on the 51.65 kg H1 is about 0.39 m/s.
  EXPECT_NEAR(std::hypot(v1[0] - v0[0], v1[1] - v0[1]), 20.0 / mass, 5e-5);
  EXPECT_NEAR(20.0 / mass, 0.387, 0.001);
}

TEST(Schedule, RandomPushesKeepTheirIntervalsAndAreHorizontal) {
  model::ModelPtr m = FreeBody();
  DisturbanceSpec spec;
  spec.random_pushes = RandomPushes{{4.0, 8.0}, 20.0, 0.1, "pelvis", 1.0};
  const Schedule schedule(spec, 11, m.get());
  const std::vector<Disturbance> pushes = schedule.StartingBetween(0, 5'000'000);  // 10000 s
  ASSERT_GT(pushes.size(), 1000u);
  EXPECT_GE(pushes[0].start_step, StepAt(1.0 + 4.0, 0.002));
  EXPECT_LE(pushes[0].start_step, StepAt(1.0 + 8.0, 0.002));
  double sum_cos = 0, sum_sin = 0, min_gap = 1e9, max_gap = 0;
  for (size_t i = 0; i < pushes.size(); ++i) {
    const Disturbance& p = pushes[i];
    EXPECT_EQ(p.source, "random_pushes");
    EXPECT_EQ(p.source_index, static_cast<int>(i));
    EXPECT_EQ(p.force[2], 0.0);
    const double magnitude = std::hypot(p.force[0], p.force[1]);
    EXPECT_NEAR(magnitude * p.duration, 20.0, 1e-12);
    sum_cos += p.force[0] / magnitude;
    sum_sin += p.force[1] / magnitude;
    if (i > 0) {
      const double gap = (p.start_step - pushes[i - 1].start_step) * 0.002;
      min_gap = std::min(min_gap, gap);
      max_gap = std::max(max_gap, gap);
    }
  }
  // Each start is rounded up to a step, so one gap may be up to a step off the drawn interval.
  EXPECT_GE(min_gap, 4.0 - 0.002 - 1e-12);
  EXPECT_LE(max_gap, 8.0 + 0.002 + 1e-12);
  EXPECT_LT(min_gap, 4.05);  // the draws do cover the interval
  EXPECT_GT(max_gap, 7.95);
  const double n = static_cast<double>(pushes.size());
  EXPECT_LT(std::abs(sum_cos / n), 4.0 / std::sqrt(2.0 * n));  // uniform direction
  EXPECT_LT(std::abs(sum_sin / n), 4.0 / std::sqrt(2.0 * n));
}

std::vector<double> Fingerprint(const std::vector<Disturbance>& events) {
  std::vector<double> values;
  for (const Disturbance& d : events) {
    values.push_back(static_cast<double>(d.start_step));
    values.insert(values.end(), d.force.begin(), d.force.end());
    values.insert(values.end(), d.delta_v.begin(), d.delta_v.end());
  }
  return values;
}

TEST(Schedule, ReproduciblePerSeedWhateverTheQueryOrder) {
  model::ModelPtr m = FreeBody();
  DisturbanceSpec spec;
  spec.random_pushes = RandomPushes{{4.0, 8.0}, 20.0, 0.1, "pelvis", 0.0};
  spec.velocity_kicks = VelocityKicks{{2.0, 3.0}, 1.0, 0.0, "pelvis", 0.0};
  const Schedule a(spec, 5, m.get());
  const Schedule b(spec, 5, m.get());
  const Schedule other(spec, 6, m.get());
  b.At(40'000);  // b generates far ahead first
  const StepEffects late = b.At(30'000);
  const std::vector<double> fa = Fingerprint(a.StartingBetween(0, 50'000));
  EXPECT_EQ(fa, Fingerprint(b.StartingBetween(0, 50'000)));
  EXPECT_NE(fa, Fingerprint(other.StartingBetween(0, 50'000)));
  EXPECT_EQ(Fingerprint(a.At(30'000).started), Fingerprint(late.started));
  // The kicks' stream does not move the pushes': the same pushes without kicks.
  DisturbanceSpec pushes_only = spec;
  pushes_only.velocity_kicks.reset();
  std::vector<Disturbance> with_kicks;
  for (const Disturbance& d : a.StartingBetween(0, 50'000)) {
    if (d.kind == Kind::kPush) with_kicks.push_back(d);
  }
  EXPECT_EQ(Fingerprint(with_kicks),
            Fingerprint(Schedule(pushes_only, 5, m.get()).StartingBetween(0, 50'000)));
}

TEST(Schedule, KickChangesTheBaseVelocityByExactlyDeltaV) {
  FloatingH1 h1;
  h1.d->qvel[0] = 0.3;
  h1.d->qvel[1] = -0.1;
  DisturbanceSpec spec;
  spec.velocity_kicks = VelocityKicks{{15.0, 15.0}, 1.0, 0.2, "pelvis", 0.0};  // legged_gym's
  const Schedule schedule(spec, 3, h1.m.get());
  const std::vector<Disturbance> kicks = schedule.StartingBetween(0, 30'000);
  ASSERT_EQ(kicks.size(), 4u);  // at 15, 30, 45, 60 s
  for (size_t i = 0; i < kicks.size(); ++i) {
    EXPECT_EQ(kicks[i].start_step, 7500 * static_cast<int64_t>(i + 1));
    EXPECT_EQ(kicks[i].kind, Kind::kKick);
    EXPECT_LE(std::abs(kicks[i].delta_v[0]), 1.0);
    EXPECT_LE(std::abs(kicks[i].delta_v[1]), 1.0);
    EXPECT_LE(std::abs(kicks[i].delta_v[2]), 0.2);
    EXPECT_EQ(kicks[i].force, (std::array<double, 3>{0, 0, 0}));
    EXPECT_NEAR(kicks[i].impulse,
                h1.m->body_subtreemass[1] * std::sqrt(kicks[i].delta_v[0] * kicks[i].delta_v[0] +
                                                      kicks[i].delta_v[1] * kicks[i].delta_v[1] +
                                                      kicks[i].delta_v[2] * kicks[i].delta_v[2]),
                1e-9);
  }
  mj_forward(h1.m.get(), h1.d.get());
  const std::array<double, 3> com0 = h1.ComVelocity();
  const std::vector<double> qvel0(h1.d->qvel, h1.d->qvel + h1.m->nv);
  EXPECT_TRUE(schedule.Apply(7499, h1.d.get()).kicks.empty());
  const StepEffects e = schedule.Apply(7500, h1.d.get());
  ASSERT_EQ(e.kicks.size(), 1u);
  ASSERT_EQ(e.started.size(), 1u);
  const std::array<double, 3> dv = e.kicks[0].delta_v;
  for (int k = 0; k < 3; ++k) EXPECT_EQ(h1.d->qvel[k], qvel0[k] + dv[k]);
  for (int k = 3; k < h1.m->nv; ++k) EXPECT_EQ(h1.d->qvel[k], qvel0[k]) << k;
  // Every body moves with the base: the whole robot's COM velocity changes by delta_v.
  mj_forward(h1.m.get(), h1.d.get());
  const std::array<double, 3> com1 = h1.ComVelocity();
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(com1[k] - com0[k], dv[k], 1e-12);
  EXPECT_TRUE(schedule.Apply(7501, h1.d.get()).kicks.empty());  // once
}

TEST(Schedule, PushesOnOneBodyAddAndIdleBodiesGetZero) {
  model::ModelPtr m = FreeBody();
  model::DataPtr d = model::MakeData(m.get());
  DisturbanceSpec spec;
  spec.pushes.push_back({0.0, "pelvis", {10.0, 0.0, 0.0}, 0.01});   // steps 0-4
  spec.pushes.push_back({0.004, "pelvis", {0.0, 5.0, 0.0}, 0.01});  // steps 2-6
  spec.pushes.push_back({0.1, "fixed", {0.0, 0.0, 1.0}, 0.002});
  const Schedule schedule(spec, 0, m.get());
  const StepEffects e = schedule.At(3);
  ASSERT_EQ(e.forces.size(), 2u);  // pelvis and fixed, in id order
  EXPECT_EQ(e.forces[0].body_id, 1);
  EXPECT_EQ(e.forces[0].force, (std::array<double, 3>{10.0, 5.0, 0.0}));
  EXPECT_EQ(e.forces[1].force, (std::array<double, 3>{0.0, 0.0, 0.0}));
  d->xfrc_applied[6 * 1 + 4] = 9.0;  // a stale torque on a pushable body is cleared
  schedule.Apply(7, d.get());
  for (int k = 0; k < 6; ++k) EXPECT_EQ(d->xfrc_applied[6 * 1 + k], 0.0) << k;
  EXPECT_EQ(schedule.At(2).started.size(), 1u);
  EXPECT_EQ(schedule.At(2).started[0].source_index, 1);
  EXPECT_EQ(schedule.At(50).started.at(0).body, "fixed");
}

TEST(Validate, BadInputsNameTheKey) {
  model::ModelPtr m = FreeBody();
  auto bad = [&](auto edit, const std::vector<std::string>& parts) {
    DisturbanceSpec s;
    edit(s);
    ExpectError([&] { Validate(s); }, parts);
    ExpectError([&] { Schedule(s, 0, m.get()); }, parts);
  };
  bad(
      [](DisturbanceSpec& s) {
        s.pushes.push_back({-1.0, "pelvis", {1, 0, 0}, 0.1});
      },
      {"pushes[0].at", "[0, inf)"});
  bad(
      [](DisturbanceSpec& s) {
        s.pushes.push_back({1.0, "pelvis", {1, 0, 0}, 0.1});
        s.pushes.push_back({1.0, "pelvis", {1, 0, 0}, 0.0});
      },
      {"pushes[1].duration", "(0, inf)"});
  bad(
      [](DisturbanceSpec& s) {
        s.pushes.push_back({1.0, "pelvis", {NAN, 0, 0}, 0.1});
      },
      {"pushes[0].force", "finite"});
  bad(
      [](DisturbanceSpec& s) {
        s.pushes.push_back({1.0, "", {1, 0, 0}, 0.1});
      },
      {"pushes[0].body", "missing"});
  bad(
      [](DisturbanceSpec& s) {
        s.random_pushes = RandomPushes{{8, 4}, 20, 0.1, "pelvis", 0};
      },
      {"random_pushes.every", "0 < lo <= hi"});
  bad(
      [](DisturbanceSpec& s) {
        s.random_pushes = RandomPushes{{0, 4}, 20, 0.1, "pelvis", 0};
      },
      {"random_pushes.every"});
  bad(
      [](DisturbanceSpec& s) {
        s.random_pushes = RandomPushes{{4, 8}, 0, 0.1, "pelvis", 0};
      },
      {"random_pushes.impulse", "(0, inf)"});
  bad(
      [](DisturbanceSpec& s) {
        s.random_pushes = RandomPushes{{0.05, 8}, 20, 0.1, "pelvis", 0};
      },
      {"random_pushes.every", "overlap"});
  bad(
      [](DisturbanceSpec& s) {
        s.random_pushes = RandomPushes{{4, 8}, 20, -0.1, "pelvis", 0};
      },
      {"random_pushes.duration"});
  bad(
      [](DisturbanceSpec& s) {
        s.velocity_kicks = VelocityKicks{{15, 15}, -1, 0, "pelvis", 0};
      },
      {"velocity_kicks.max_dv_xy", "[0, inf)"});
  bad(
      [](DisturbanceSpec& s) {
        s.velocity_kicks = VelocityKicks{{15, 15}, 1, NAN, "pelvis", 0};
      },
      {"velocity_kicks.max_dv_z"});
  bad(
      [](DisturbanceSpec& s) {
        s.velocity_kicks = VelocityKicks{{-1, 15}, 1, 0, "pelvis", 0};
      },
      {"velocity_kicks.every"});

  DisturbanceSpec unknown;
  unknown.pushes.push_back({1.0, "torso", {1, 0, 0}, 0.1});
  ExpectError([&] { Schedule(unknown, 0, m.get()); },
              {"pushes[0].body", "'torso'", "allowed: pelvis, fixed"});
  DisturbanceSpec no_free;
  no_free.velocity_kicks = VelocityKicks{{15, 15}, 1, 0, "fixed", 0};
  ExpectError([&] { Schedule(no_free, 0, m.get()); },
              {"velocity_kicks.body", "'fixed'", "no free joint"});
}

}  // namespace
}  // namespace hbmpc::disturbances
