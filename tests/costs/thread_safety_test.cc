// Residual is const, allocation-free and safe to call from several threads at once.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "costs/task_cost.h"
#include "model/reset.h"
#include "tests/costs/h1_scene.h"
#include "tests/support/allocation_counter.h"

namespace hbmpc::costs {
namespace {

using testing::H1Scene;

class ResidualConcurrency : public ::testing::TestWithParam<const char*> {};

TEST_P(ResidualConcurrency, DoesNotAllocate) {
  H1Scene scene(GetParam());
  for (const char* variant : {"shaped", "hb"}) {
    const auto cost = MakeTaskCost(scene.m.get(), GetParam(), variant);
    std::vector<double> r(cost->residual_dim());
    const ResidualInputs in = scene.Inputs();
    long count = 0;
    {
      hbmpc::testing::CountAllocations allocations;
      cost->Residual(scene.m.get(), in, r.data());
      count = allocations.count();
    }
    EXPECT_EQ(count, 0) << variant;
  }
}

TEST_P(ResidualConcurrency, TwoThreadsComputeIdenticalResiduals) {
  H1Scene scene(GetParam());
  const auto cost = MakeTaskCost(scene.m.get(), GetParam(), "shaped");
  // Two different states, so that shared scratch (if any) would mix them up.
  model::ResetToKeyframe(scene.m.get(), scene.d.get(), "home", 11, 0.05);
  const std::vector<double> sensors_a(scene.d->sensordata,
                                      scene.d->sensordata + scene.m->nsensordata);
  const std::vector<double> qpos_a(scene.d->qpos, scene.d->qpos + scene.m->nq);
  ResidualInputs a = scene.Inputs();
  a.sensordata = sensors_a.data();
  a.qpos = qpos_a.data();
  model::ResetToKeyframe(scene.m.get(), scene.d.get(), "home", 12, 0.05);
  const ResidualInputs b = scene.Inputs();

  const std::vector<double> expected_a = testing::ResidualAt(*cost, scene.m.get(), a);
  const std::vector<double> expected_b = testing::ResidualAt(*cost, scene.m.get(), b);
  ASSERT_NE(expected_a, expected_b);
  constexpr int kRepeats = 2000;
  const auto run = [&](const ResidualInputs& in, const std::vector<double>& expected,
                       int* mismatches) {
    std::vector<double> r(cost->residual_dim());
    for (int k = 0; k < kRepeats; ++k) {
      cost->Residual(scene.m.get(), in, r.data());
      if (r != expected) ++*mismatches;
    }
  };
  int mismatches_a = 0, mismatches_b = 0;
  std::thread thread_a(run, std::cref(a), std::cref(expected_a), &mismatches_a);
  std::thread thread_b(run, std::cref(b), std::cref(expected_b), &mismatches_b);
  thread_a.join();
  thread_b.join();
  EXPECT_EQ(mismatches_a, 0);
  EXPECT_EQ(mismatches_b, 0);
}

INSTANTIATE_TEST_SUITE_P(Tasks, ResidualConcurrency, ::testing::Values("stand", "walk", "push"));

}  // namespace
}  // namespace hbmpc::costs
