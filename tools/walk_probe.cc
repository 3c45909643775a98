// walk_probe: sim + planner in one process, no LCM, the lockstep loop of `hbmpc run` (plan from
// the state, adopt the plan, step plan_every physics steps, score HumanoidBench's reward). It
// prints what the score alone hides: per window, the pelvis-subtree forward speed, head height,
// and the mean of each reward factor, so one can see whether a slow Walk is slow, stooped or
// paying for actuator force.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "costs/task_cost.h"
#include "hbmpc_msgs/plan_t.hpp"
#include "model/model.h"
#include "model/reset.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan_message.h"
#include "rewards/reward.h"
#include "sim_server/simulation.h"

namespace {

using hbmpc::rewards::Factor;

std::map<std::string, double> ParseAssignments(const std::vector<std::string>& args) {
  std::map<std::string, double> out;
  for (const std::string& arg : args) {
    const size_t eq = arg.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(arg + ": expected name=value");
    out[arg.substr(0, eq)] = std::stod(arg.substr(eq + 1));
  }
  return out;
}

struct WindowMeans {
  int count = 0;
  double vx = 0, vy = 0, yaw = 0, head = 0, reward = 0, small_control = 0, move = 0, stand = 0;

  void Add(double v, double v_y, double yaw_deg, double h, const hbmpc::rewards::RewardResult& r) {
    ++count;
    vx += v;
    vy += v_y;
    yaw += yaw_deg;
    head += h;
    reward += r.reward;
    small_control += r[Factor::kSmallControl];
    move += r[Factor::kMove];
    stand += r[Factor::kStandReward];
  }
  void Print(double t) const {
    const double n = count;
    std::printf(
        "t %5.2f  vx %5.2f  vy %5.2f  pelvis yaw %6.1f deg  head %4.2f  reward %5.3f  "
        "small_control %5.3f  move %5.3f"
        "  stand %5.3f\n",
        t, vx / n, vy / n, yaw / n, head / n, reward / n, small_control / n, move / n, stand / n);
  }
};

}  // namespace

int main(int argc, char** argv) {
  using namespace hbmpc;
  CLI::App app{"walk_probe: in-process lockstep episode with per-window reward factors"};
  std::string task = "walk", cost_variant = "shaped", planner_name = "ilqg";
  int iterations = 1, plan_every = 10, threads = 0;
  double seconds = 4, window = 1;
  uint64_t seed = 0;
  std::vector<std::string> setting_args, param_args;
  app.add_option("--task", task)->capture_default_str();
  app.add_option("--cost", cost_variant)->capture_default_str();
  app.add_option("--planner", planner_name)->capture_default_str();
  app.add_option("--iterations", iterations)->capture_default_str();
  app.add_option("--plan-every", plan_every, "physics steps per plan")->capture_default_str();
  app.add_option("--threads", threads)->capture_default_str();
  app.add_option("--seconds", seconds)->capture_default_str();
  app.add_option("--window", window, "seconds per printed line")->capture_default_str();
  app.add_option("--seed", seed)->capture_default_str();
  app.add_option("--setting", setting_args, "planner setting name=value");
  app.add_option("--param", param_args, "cost parameter name=value");
  CLI11_PARSE(app, argc, argv);

  const rewards::TaskKind kind = rewards::ParseTaskKind(task);
  sim_server::Simulation simulation(model::LoadModel(model::ResolveScene(task)));
  const mjModel* m = simulation.model();
  std::unique_ptr<costs::Cost> cost = costs::MakeTaskCost(m, task, cost_variant);
  for (const auto& [name, value] : ParseAssignments(param_args)) cost->SetParameter(name, value);
  std::unique_ptr<mpc_server::Planner> planner =
      mpc_server::MakePlanner(planner_name, m, ParseAssignments(setting_args));
  planner->SetCost(cost.get());
  if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  mpc_server::ThreadPool pool(threads);
  const rewards::Reward reward(m, kind);
  const rewards::Goals goals;
  const int pelvis_vel = mj_name2id(m, mjOBJ_SENSOR, "pelvis_subtreelinvel");
  const int head = mj_name2id(m, mjOBJ_SENSOR, "head_pos");
  const int pelvis_x = mj_name2id(m, mjOBJ_SENSOR, "pelvis_xaxis");
  if (pelvis_vel < 0 || head < 0 || pelvis_x < 0)
    throw std::runtime_error("scene lacks the probe's sensors");

  simulation.Reset({.episode_id = 1, .seed = seed, .noise = 0.01});
  const mjData* d = simulation.data();
  mpc_server::PlannerState state;
  hbmpc_msgs::plan_t msg{};
  plan::Plan plan;
  WindowMeans means;
  double score = 0, planner_ms = 0, step_size_sum = 0;
  int improved = 0;
  int64_t seq = 0;
  const int env_steps = static_cast<int>(std::lround(seconds / (plan_every * m->opt.timestep)));
  const int steps_per_window =
      static_cast<int>(std::lround(window / (plan_every * m->opt.timestep)));
  for (int step = 0; step < env_steps; ++step) {
    state.time = d->time;
    state.qpos.assign(d->qpos, d->qpos + m->nq);
    state.qvel.assign(d->qvel, d->qvel + m->nv);
    state.act.assign(d->act, d->act + m->na);
    state.ctrl.assign(d->ctrl, d->ctrl + m->nu);
    planner->SetState(state);
    for (int i = 0; i < iterations; ++i) {
      planner->Iterate(&pool);
      planner_ms += planner->stats().total_ms;
      step_size_sum += planner->stats().step_size;
      improved += planner->stats().improved ? 1 : 0;
    }
    planner->GetPlan(&plan);
    plan::ToMessage(plan, &msg);
    msg.episode_id = 1;
    msg.answers_state_seq = seq++;
    msg.model_fingerprint = simulation.fingerprint();
    simulation.OfferPlan(msg);
    for (int k = 0; k < plan_every; ++k) simulation.Step();
    const auto result = reward.Compute(std::span<const double>(d->sensordata, m->nsensordata),
                                       std::span<const double>(d->ctrl, m->nu), goals);
    score += result.reward;
    const double* velocity = d->sensordata + m->sensor_adr[pelvis_vel];
    const double* x_axis = d->sensordata + m->sensor_adr[pelvis_x];
    means.Add(velocity[0], velocity[1], std::atan2(x_axis[1], x_axis[0]) * 180.0 / M_PI,
              d->sensordata[m->sensor_adr[head] + 2], result);
    if (means.count == steps_per_window || step + 1 == env_steps) {
      means.Print(d->time);
      means = {};
    }
    if (rewards::Fell(std::span<const double>(d->qpos, m->nq))) {
      std::printf("fell at t %.2f\n", d->time);
      break;
    }
  }
  const double total_iterations = static_cast<double>(env_steps) * iterations;
  std::printf(
      "score %.1f over %d steps (%.1f per 1000), planner %.1f ms/iteration, mean step %.3f,"
      " improved %.0f%%\n",
      score, env_steps, 1000.0 * score / env_steps, planner_ms / total_iterations,
      step_size_sum / total_iterations, 100.0 * improved / total_iterations);
  return 0;
}
