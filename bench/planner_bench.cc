// Planner benchmark (issue 3): ms per iteration of iLQG on Stand and Walk and predictive sampling
// on Push, from a standing state, with 1 thread and with all threads, against the floor — the
// MuJoCo calls an iteration cannot avoid (its mjd_transitionFD and mj_step/mj_forward calls), timed
// alone in the same run on the same states — and a plain compute loop's 1-vs-N-thread scaling, so
// that thread efficiency is judged against what the machine gives. And, for issue 7, each case
// with the planner settings of its realtime scenario (scenarios/TASK_realtime.yaml) against the
// lockstep settings, iterations alternating between the two on all threads, so that the speed-up
// of the realtime settings is measured side by side in one run. JSON on stdout (and --out).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "bus/logging.h"
#include "costs/task_cost.h"
#include "model/model.h"
#include "model/mujoco_log.h"
#include "model/reset.h"
#include "mpc_server/ilqg/ilqg_settings.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/rollout/rollout.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan.h"
#include "scenario/scenario.h"

namespace {

using namespace hbmpc;
using Clock = std::chrono::steady_clock;

double Ms(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n == 0 ? 0 : (n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]));
}

struct Case {
  std::string name, task, planner;
  std::map<std::string, double> settings;
};

// The planner's standing start: `home` without noise, servos holding it.
mpc_server::PlannerState StandingState(const mjModel* m) {
  model::DataPtr d = model::MakeData(m);
  model::ResetToKeyframe(m, d.get(), "home", 0, 0.0);
  mpc_server::PlannerState s;
  s.time = d->time;
  s.qpos.assign(d->qpos, d->qpos + m->nq);
  s.qvel.assign(d->qvel, d->qvel + m->nv);
  s.act.assign(d->act, d->act + m->na);
  s.mocap_pos.assign(d->mocap_pos, d->mocap_pos + 3 * m->nmocap);
  s.mocap_quat.assign(d->mocap_quat, d->mocap_quat + 4 * m->nmocap);
  for (int i = 0; i < m->nu; ++i)
    s.ctrl.push_back(d->qpos[m->jnt_qposadr[m->actuator_trnid[2 * i]]]);
  return s;
}

// The floor of one iteration: `fd_calls` mjd_transitionFD (forward differences, with the sensor
// matrices, as iLQG calls it) at the plan's knot states, and `rollouts` rollouts of `steps` − 1
// mj_step plus one mj_forward, split over the pool's threads as the planner splits them.
double FloorMs(const mjModel* planning_model, const mpc_server::PlannerState& start,
               const plan::Plan& plan, int fd_calls, int rollouts, int steps,
               mpc_server::ThreadPool* pool) {
  const mjModel* m = planning_model;
  const int ndx = 2 * m->nv + m->na;
  std::vector<model::DataPtr> datas;
  std::vector<std::vector<double>> a(pool->num_threads()), b(pool->num_threads()),
      c(pool->num_threads()), dd(pool->num_threads());
  for (int t = 0; t < pool->num_threads(); ++t) {
    datas.push_back(model::MakeData(m));
    a[t].resize(ndx * ndx);
    b[t].resize(ndx * m->nu);
    c[t].resize(m->nsensordata * ndx);
    dd[t].resize(m->nsensordata * m->nu);
  }
  auto set_state = [&](mjData* d, int knot) {
    // As the planner prepares a knot: a zero solver warm start, so that the floor's constraint
    // solver does the same number of iterations as the planner's (a stale warm start costs more).
    mpc_server::rollout::ResetStepInputs(m, d);
    const int k = std::min(knot, plan.num_feedback_knots - 1);
    if (k >= 0) {
      std::copy_n(plan.QposRef(k), m->nq, d->qpos);
      std::copy_n(plan.QvelRef(k), m->nv, d->qvel);
    } else {
      std::copy(start.qpos.begin(), start.qpos.end(), d->qpos);
      std::copy(start.qvel.begin(), start.qvel.end(), d->qvel);
    }
    std::copy(start.mocap_pos.begin(), start.mocap_pos.end(), d->mocap_pos);
    std::copy_n(plan.Action(std::min(knot, plan.NumKnots() - 1)), m->nu, d->ctrl);
  };
  // Prepare each thread's data once (outside the timing).
  for (auto& d : datas) {
    set_state(d.get(), 0);
    mj_forward(m, d.get());
  }
  const auto start_time = Clock::now();
  pool->ParallelFor(fd_calls, [&](int i, int thread) {
    mjData* d = datas[thread].get();
    set_state(d, i);
    mjd_transitionFD(m, d, 1e-6, 0, a[thread].data(), b[thread].data(), c[thread].data(),
                     dd[thread].data());
  });
  pool->ParallelFor(rollouts, [&](int, int thread) {
    mjData* d = datas[thread].get();
    mpc_server::rollout::ResetStepInputs(m, d);
    std::copy(start.qpos.begin(), start.qpos.end(), d->qpos);
    std::copy(start.qvel.begin(), start.qvel.end(), d->qvel);
    d->time = start.time;
    for (int t = 0; t < steps - 1; ++t) {
      std::copy_n(plan.Action(std::min(t, plan.NumKnots() - 1)), m->nu, d->ctrl);
      mj_step(m, d);
    }
    mj_forward(m, d);
  });
  return Ms(start_time, Clock::now());
}

// A plain floating-point loop: how much faster N threads do independent work than one.
double ComputeLoopScaling(int threads) {
  auto work = [](int n) {
    volatile double sink = 0;
    double x = 1.0;
    for (int i = 0; i < n; ++i) x = x * 1.0000001 + 1e-9;
    sink = x;
    (void)sink;
  };
  const int n = 200'000'000;
  std::vector<double> one, many;
  for (int rep = 0; rep < 3; ++rep) {
    auto t0 = Clock::now();
    work(n);
    one.push_back(Ms(t0, Clock::now()));
    t0 = Clock::now();
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work, n);
    for (auto& t : pool) t.join();
    many.push_back(Ms(t0, Clock::now()));
  }
  return threads * Median(one) / Median(many);
}

// The 1-minute load average: a noisy machine's numbers should say how noisy it was.
double LoadAverage() {
  double one_minute = -1;
  std::ifstream("/proc/loadavg") >> one_minute;
  return one_minute;
}

// `git describe --always --dirty` of the source tree, or "unknown".
std::string SourceCommit() {
  std::string commit = "unknown";
  if (FILE* git = popen("git -C " HBMPC_SOURCE_DIR " describe --always --dirty 2>/dev/null", "r")) {
    char line[128] = {};
    if (fgets(line, sizeof line, git) != nullptr) {
      commit = line;
      while (!commit.empty() && (commit.back() == '\n' || commit.back() == ' ')) commit.pop_back();
    }
    pclose(git);
  }
  return commit;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"planner_bench: planner iteration time against its MuJoCo floor"};
  int iterations = 20;
  int threads_all = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  std::string out, only;
  bool skip_scaling = false;
  app.add_option("--case", only, "run only this case (stand_ilqg, walk_ilqg, push_sampling)");
  app.add_flag("--skip-scaling", skip_scaling,
               "skip the compute-loop scaling (e.g. under callgrind)");
  app.add_option("--iterations", iterations, "timed iterations per case (median)")
      ->capture_default_str();
  app.add_option("--threads", threads_all, "the 'all threads' count")->capture_default_str();
  app.add_option("--out", out, "write the JSON report here too");
  std::string scenarios_dir = HBMPC_SOURCE_DIR "/scenarios";
  app.add_option("--scenarios", scenarios_dir, "where the TASK_realtime.yaml scenarios are")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  bus::LogToStderr("planner_bench");
  model::RouteMuJoCoMessagesToLog();

  const std::vector<Case> cases = {
      {"stand_ilqg", "stand", "ilqg", {{"horizon", 0.35}, {"planning_timestep", 0.015}}},
      {"walk_ilqg", "walk", "ilqg", {{"horizon", 0.35}, {"planning_timestep", 0.015}}},
      {"push_sampling",
       "push",
       "sampling",
       {{"horizon", 1.0},
        {"planning_timestep", 0.015},
        {"num_candidates", 10},
        {"num_knots", 3},
        {"interpolation", 2}}},
  };
  nlohmann::json report = {{"benchmark", "planner"},
                           {"iterations", iterations},
                           {"commit", SourceCommit()},
                           {"load_average_at_start", LoadAverage()}};
  report["compute_loop_scaling"] = skip_scaling ? 0.0 : ComputeLoopScaling(threads_all);
  for (const Case& c : cases) {
    if (!only.empty() && c.name != only) continue;
    model::ModelPtr model = model::LoadModel(model::ResolveScene(c.task));
    nlohmann::json row;
    std::map<int, double> median_ms;
    for (int threads : {1, threads_all}) {
      // The floor's derivatives are taken at the plan's reference states, so iLQG hands out every
      // knot's (the setting changes what GetPlan returns, not the iteration).
      std::map<std::string, double> settings = c.settings;
      if (c.planner == "ilqg") settings["feedback_horizon"] = settings.at("horizon");
      auto planner = mpc_server::MakePlanner(c.planner, model.get(), settings);
      auto cost = costs::MakeTaskCost(model.get(), c.task, "shaped");
      planner->SetCost(cost.get());
      const mpc_server::PlannerState state = StandingState(model.get());
      mpc_server::ThreadPool pool(threads);
      std::vector<double> total, derivatives, backward, rollouts, floor;
      for (int i = 0; i < iterations + 3; ++i) {
        planner->SetState(state);
        planner->Iterate(&pool);
        if (i < 3) continue;  // warm-up: allocation of per-thread scratch, caches
        const auto& s = planner->stats();
        total.push_back(s.total_ms);
        derivatives.push_back(s.derivatives_ms);
        backward.push_back(s.backward_pass_ms);
        rollouts.push_back(s.rollouts_ms);
        plan::Plan plan;
        planner->GetPlan(&plan);
        // A copy of the planning model: the planner's own has the planning timestep.
        model::ModelPtr planning(mj_copyModel(nullptr, model.get()));
        planning->opt.timestep = c.settings.at("planning_timestep");
        const int steps =
            static_cast<int>(std::floor(c.settings.at("horizon") / planning->opt.timestep + 1));
        const bool ilqg = c.planner == "ilqg";
        const int fd_calls = ilqg ? steps : 0;
        // iLQG: the nominal rollout and one per line-search step size.
        const int step_sizes = c.settings.count("num_step_sizes")
                                   ? static_cast<int>(c.settings.at("num_step_sizes"))
                                   : mpc_server::ilqg::IlqgSettings{}.num_step_sizes;
        const int rollout_count =
            ilqg ? 1 + step_sizes : static_cast<int>(c.settings.at("num_candidates"));
        floor.push_back(
            FloorMs(planning.get(), state, plan, fd_calls, rollout_count, steps, &pool));
      }
      const std::string key = std::to_string(threads) + (threads == 1 ? "_thread" : "_threads");
      row[key] = {{"iteration_ms_median", Median(total)},
                  {"derivatives_ms_median", Median(derivatives)},
                  {"backward_pass_ms_median", Median(backward)},
                  {"rollouts_ms_median", Median(rollouts)},
                  {"floor_ms_median", Median(floor)},
                  {"ratio_iteration_to_floor", Median(total) / Median(floor)}};
      median_ms[threads] = Median(total);
      spdlog::info("{} with {} thread(s): {:.1f} ms per iteration, floor {:.1f} ms", c.name,
                   threads, Median(total), Median(floor));
    }
    if (c.planner == "ilqg") {
      // What derivative skipping buys (1 thread): FD at every (skip + 1)-th knot, the rest
      // interpolated. The main rows above use no skipping.
      for (int skip : {1, 2}) {
        auto settings = c.settings;
        settings["derivative_skip"] = skip;
        auto planner = mpc_server::MakePlanner(c.planner, model.get(), settings);
        auto cost = costs::MakeTaskCost(model.get(), c.task, "shaped");
        planner->SetCost(cost.get());
        const mpc_server::PlannerState state = StandingState(model.get());
        mpc_server::ThreadPool pool(1);
        std::vector<double> total;
        for (int i = 0; i < iterations + 3; ++i) {
          planner->SetState(state);
          planner->Iterate(&pool);
          if (i >= 3) total.push_back(planner->stats().total_ms);
        }
        row["derivative_skip_" + std::to_string(skip) + "_1_thread_ms_median"] = Median(total);
      }
    }
    if (threads_all > 1 && !skip_scaling) {
      const double speedup = median_ms[1] / median_ms[threads_all];
      row["speedup"] = speedup;
      row["thread_efficiency_vs_machine"] = speedup / report["compute_loop_scaling"].get<double>();
    }
    report["cases"][c.name] = row;
  }
  // Realtime settings against lockstep settings, all threads, alternating iteration by iteration.
  for (const Case& c : cases) {
    if (!only.empty() && c.name != only) continue;
    const std::string path = scenarios_dir + "/" + c.task + "_realtime.yaml";
    std::map<std::string, double> realtime_settings = c.settings;
    for (const auto& [name, value] : scenario::LoadScenario(path).planner_settings) {
      realtime_settings[name] = value;
    }
    model::ModelPtr model = model::LoadModel(model::ResolveScene(c.task));
    const mpc_server::PlannerState state = StandingState(model.get());
    mpc_server::ThreadPool pool(threads_all);
    struct Side {
      std::unique_ptr<mpc_server::Planner> planner;
      std::unique_ptr<costs::Cost> cost;
      std::vector<double> total, derivatives, backward, rollouts;
    };
    std::map<std::string, Side> sides;
    for (const auto& [label, settings] :
         {std::pair{"lockstep", c.settings}, std::pair{"realtime", realtime_settings}}) {
      Side& side = sides[label];
      side.planner = mpc_server::MakePlanner(c.planner, model.get(), settings);
      side.cost = costs::MakeTaskCost(model.get(), c.task, "shaped");
      side.planner->SetCost(side.cost.get());
    }
    for (int i = 0; i < iterations + 3; ++i) {
      for (auto& [label, side] : sides) {
        side.planner->SetState(state);
        side.planner->Iterate(&pool);
        if (i < 3) continue;
        const auto& st = side.planner->stats();
        side.total.push_back(st.total_ms);
        side.derivatives.push_back(st.derivatives_ms);
        side.backward.push_back(st.backward_pass_ms);
        side.rollouts.push_back(st.rollouts_ms);
      }
    }
    nlohmann::json row = {
        {"scenario", path}, {"threads", threads_all}, {"realtime_settings", realtime_settings}};
    for (auto& [label, side] : sides) {
      row[label] = {{"iteration_ms_median", Median(side.total)},
                    {"derivatives_ms_median", Median(side.derivatives)},
                    {"backward_pass_ms_median", Median(side.backward)},
                    {"rollouts_ms_median", Median(side.rollouts)}};
    }
    row["speedup"] = Median(sides["lockstep"].total) / Median(sides["realtime"].total);
    spdlog::info("{}: realtime settings {:.1f} ms against lockstep settings {:.1f} ms ({} threads)",
                 c.name, Median(sides["realtime"].total), Median(sides["lockstep"].total),
                 threads_all);
    report["realtime_settings"][c.name] = row;
  }
  report["load_average_at_end"] = LoadAverage();
  report["targets"] = {{"ilqg_ratio_to_floor_1_thread", 1.25},
                       {"sampling_ratio_to_floor_1_thread", 1.1},
                       {"thread_efficiency_vs_machine", 0.8},
                       {"stand_walk_ilqg_ms_1_thread", 35}};
  std::cout << report.dump(2) << std::endl;
  if (!out.empty()) std::ofstream(out) << report.dump(2) << "\n";
  return 0;
}
