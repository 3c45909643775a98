// State estimator benchmark: the cost of one 500 Hz update on one core (issue 20's target: 0.5 ms),
// and, for the comparison with an EKF over the whole MuJoCo state, what that filter's prediction
// would cost on the H1: one mj_step and one mjd_transitionFD Jacobian.
//
// build/bin/estimator_bench [--out FILE] [--steps N]: Stand and Walk scenes, a squatting, twisting
// robot held up by a balance controller (the estimator tests' motion), sensor messages made first
// from the simulation, then each message timed through the estimator alone (filter and leg
// kinematics) and through the process's whole per-message work (checks, filter, the state message
// with its mj_forward for sensordata; a state every step, the worst case).

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cmath>
#include <ctime>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <vector>

#include "bus/clock.h"
#include "bus/counters.h"
#include "model/model.h"
#include "state_estimator/estimator_node.h"
#include "state_estimator/sensors_message.h"
#include "tests/state_estimator/mujoco_sensors.h"

namespace {

using namespace hbmpc;
using namespace hbmpc::state_estimator;

double Quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(q * static_cast<double>(v.size())))];
}

// This thread's CPU time: on a loaded machine the wall time of a 50 us update is mostly the time
// it waited for a core, which is the machine's, not the estimator's.
double ThreadCpuSeconds() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// Wall and CPU microseconds of fn, appended to the two series.
template <class Fn>
void Time(Fn&& fn, std::vector<double>* wall_us, std::vector<double>* cpu_us) {
  const double w0 = bus::MonotonicSeconds(), c0 = ThreadCpuSeconds();
  fn();
  const double c1 = ThreadCpuSeconds(), w1 = bus::MonotonicSeconds();
  wall_us->push_back(1e6 * (w1 - w0));
  cpu_us->push_back(1e6 * (c1 - c0));
}

double LoadAverage() {
  double one_minute = -1;
  std::ifstream("/proc/loadavg") >> one_minute;
  return one_minute;
}

// The messages of `steps` physics steps: home pose, ankles balancing, squat, torso twist, arms.
std::vector<hbmpc_msgs::robot_sensors_t> MakeMessages(const mjModel* m, int steps) {
  model::DataPtr d = model::MakeData(m);
  mj_resetDataKeyframe(m, d.get(), mj_name2id(m, mjOBJ_KEY, "home"));
  const RobotLayout l = MakeRobotLayout(m);
  const int lf = mj_name2id(m, mjOBJ_SITE, "left_foot"),
            rf = mj_name2id(m, mjOBJ_SITE, "right_foot");
  const auto id = [&](const char* name) { return mj_name2id(m, mjOBJ_ACTUATOR, name); };
  std::vector<hbmpc_msgs::robot_sensors_t> out;
  for (int i = 0; i <= steps; ++i) {
    SensorReading r;
    if (i == 0) {
      r = testing::Now(m, d.get(), l);
    } else {
      mju_copy(d->ctrl, m->key_ctrl, m->nu);
      const double t = d->time, squat = 0.05 * (1 - std::cos(M_PI * t));
      const double balance =
          20 * (d->subtree_com[0] - (0.5 * (d->site_xpos[3 * lf] + d->site_xpos[3 * rf]) + 0.05)) +
          4 * d->qvel[0];
      for (const char* side : {"left", "right"}) {
        const std::string s(side);
        d->ctrl[id((s + "_hip_pitch").c_str())] -= squat;
        d->ctrl[id((s + "_knee").c_str())] += 2 * squat;
        d->ctrl[id((s + "_ankle").c_str())] += balance - squat;
      }
      d->ctrl[id("torso")] += 0.3 * std::sin(2 * M_PI * 0.8 * t);
      r = testing::Step(m, d.get(), l);
    }
    out.push_back(testing::ToMessage(m, d.get(), l, r, /*episode_id=*/1, i, /*state_seq=*/i,
                                     /*awaiting_plan=*/false));
  }
  return out;
}

nlohmann::json Stats(const std::vector<double>& wall_us, const std::vector<double>& cpu_us) {
  return {{"median_us", Quantile(wall_us, 0.5)},  {"p99_us", Quantile(wall_us, 0.99)},
          {"max_us", Quantile(wall_us, 1.0)},     {"cpu_median_us", Quantile(cpu_us, 0.5)},
          {"cpu_p99_us", Quantile(cpu_us, 0.99)}, {"samples", wall_us.size()}};
}

nlohmann::json BenchScene(const std::string& scene, int steps) {
  const model::ModelPtr m = model::LoadModel(model::ResolveScene(scene));
  const std::vector<hbmpc_msgs::robot_sensors_t> messages = MakeMessages(m.get(), steps);

  // The estimator alone.
  std::vector<double> estimator_us, estimator_cpu;
  {
    Estimator estimator(m.get());
    SensorReading r;
    ToReading(messages[0], &r);
    estimator.Initialize(r, {});
    for (size_t i = 1; i < messages.size(); ++i) {
      ToReading(messages[i], &r);
      Time([&] { estimator.Update(r, m->opt.timestep); }, &estimator_us, &estimator_cpu);
    }
  }
  // The process's whole per-message work.
  std::vector<double> node_us, node_cpu;
  {
    bus::Counters counters;
    EstimatorNode node(m.get(), NodeConfig{}, &counters);
    node.Process(messages[0]);
    for (size_t i = 1; i < messages.size(); ++i) {
      Time([&] { node.Process(messages[i]); }, &node_us, &node_cpu);
    }
  }
  // What a full-state EKF would pay per update for its prediction: a step and its Jacobian
  // (mjd_transitionFD, forward differences as the planner uses, and centred).
  model::DataPtr d = model::MakeData(m.get());
  mj_resetDataKeyframe(m.get(), d.get(), mj_name2id(m.get(), mjOBJ_KEY, "home"));
  mju_copy(d->ctrl, m->key_ctrl, m->nu);
  for (int i = 0; i < 100; ++i) mj_step(m.get(), d.get());  // standing, in contact
  const int nx = 2 * m->nv + m->na;
  std::vector<double> a(nx * nx), b(nx * m->nu);
  std::vector<double> step_us, fd_us, fd_centred_us, step_cpu, fd_cpu, fd_centred_cpu;
  model::DataPtr scratch = model::MakeData(m.get());
  for (int rep = 0; rep < 50; ++rep) {
    mj_copyData(scratch.get(), m.get(), d.get());
    Time([&] { mj_step(m.get(), scratch.get()); }, &step_us, &step_cpu);
    Time([&] { mjd_transitionFD(m.get(), d.get(), 1e-6, 0, a.data(), b.data(), nullptr, nullptr); },
         &fd_us, &fd_cpu);
    Time([&] { mjd_transitionFD(m.get(), d.get(), 1e-6, 1, a.data(), b.data(), nullptr, nullptr); },
         &fd_centred_us, &fd_centred_cpu);
  }
  return {{"scene", scene},
          {"updates", estimator_us.size()},
          {"estimator_update", Stats(estimator_us, estimator_cpu)},
          {"process_per_message", Stats(node_us, node_cpu)},
          {"full_state_ekf",
           {{"state_dimension", nx},
            {"mj_step", Stats(step_us, step_cpu)},
            {"mjd_transitionFD_forward", Stats(fd_us, fd_cpu)},
            {"mjd_transitionFD_centred", Stats(fd_centred_us, fd_centred_cpu)}}}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"estimator_bench: the state estimator's cost per 500 Hz update"};
  std::string out;
  int steps = 5000;
  app.add_option("--out", out, "write the JSON report here too");
  app.add_option("--steps", steps, "physics steps (messages) per scene")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  nlohmann::json report = {{"benchmark", "estimator_bench"},
                           {"target_us_per_update", 500},
                           {"load_average_at_start", LoadAverage()}};
  for (const char* scene : {"stand", "walk"}) report["scenes"].push_back(BenchScene(scene, steps));
  report["load_average_at_end"] = LoadAverage();
  std::cout << report.dump(2) << std::endl;
  if (!out.empty()) std::ofstream(out) << report.dump(2) << "\n";
  return 0;
}
