// walk_probe: sim + planner in one process, no LCM, the lockstep loop of `hbmpc run` (plan from
// the state, adopt the plan, step plan_every physics steps, score HumanoidBench's reward). It
// prints what the score alone hides: per window, the pelvis-subtree forward speed, head height,
// and the mean of each reward factor, so one can see whether a slow Walk is slow, stooped or
// paying for actuator force. With --plant / --planner-model (plant/README.md's keys as JSON) the
// sim and the planner run different models, and each window also reports how much friction the
// robot's contacts used: the largest tangential/normal force ratio, and the share of physics steps
// where some contact used more than --friction-watch of it.

#include <CLI/CLI.hpp>
#include <array>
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
#include "plant/plant.h"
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

// The friction a foot uses: for each robot body touching something outside the robot, the sum of
// its contact forces in the world frame, |horizontal| / vertical; the largest over bodies that
// carry more than 50 N (a tenth of the robot's weight: scuffing swing feet do not count).
double MaxFrictionRatio(const mjModel* m, const mjData* d, int robot_root) {
  std::map<int, std::array<double, 3>> per_body;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& c = d->contact[i];
    const int b1 = m->geom_bodyid[c.geom1], b2 = m->geom_bodyid[c.geom2];
    const bool r1 = m->body_rootid[b1] == robot_root, r2 = m->body_rootid[b2] == robot_root;
    if (r1 == r2) continue;
    mjtNum f[6];
    mj_contactForce(m, d, i, f);
    // World force from the contact frame (rows: normal, tangents); on the robot body it pushes
    // away from the other geom, i.e. up for the floor.
    std::array<double, 3> w{};
    for (int k = 0; k < 3; ++k) {
      w[k] = c.frame[k] * f[0] + c.frame[3 + k] * f[1] + c.frame[6 + k] * f[2];
    }
    const double sign = (r2 ? 1.0 : -1.0);
    auto& sum = per_body[r1 ? b1 : b2];
    for (int k = 0; k < 3; ++k) sum[k] += sign * w[k];
  }
  double worst = 0.0;
  for (const auto& [body, f] : per_body) {
    const double vertical = std::abs(f[2]);
    if (vertical < 50.0) continue;
    worst = std::max(worst, std::hypot(f[0], f[1]) / vertical);
  }
  return worst;
}

hbmpc::plant::PlantSpec SpecFlag(const std::string& json) {
  return json.empty() ? hbmpc::plant::PlantSpec{}
                      : hbmpc::plant::PlantSpecFromJson(nlohmann::json::parse(json));
}

struct WindowMeans {
  int count = 0;
  double vx = 0, vy = 0, yaw = 0, head = 0, reward = 0, small_control = 0, move = 0, stand = 0;
  double friction_max = 0;
  int physics_steps = 0, steps_over_watch = 0;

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
        "  stand %5.3f  friction max %4.2f over-watch %4.1f%%\n",
        t, vx / n, vy / n, yaw / n, head / n, reward / n, small_control / n, move / n, stand / n,
        friction_max, 100.0 * steps_over_watch / std::max(1, physics_steps));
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
  std::string plant_json, planner_model_json;
  double friction_watch = 0.45;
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
  app.add_option("--plant", plant_json, "the sim's plant (JSON of plant keys)");
  app.add_option("--planner-model", planner_model_json, "the planner's model changes (JSON)");
  app.add_option("--friction-watch", friction_watch, "friction ratio a window counts steps over")
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  const rewards::TaskKind kind = rewards::ParseTaskKind(task);
  sim_server::Simulation simulation(model::LoadModel(model::ResolveScene(task)));
  simulation.SetPlant(SpecFlag(plant_json), {});
  const mjModel* m = simulation.model();
  model::ModelPtr planner_model = model::LoadModel(model::ResolveScene(task));
  plant::ApplyPlant(SpecFlag(planner_model_json), planner_model.get());
  const mjModel* pm = planner_model.get();
  std::unique_ptr<costs::Cost> cost = costs::MakeTaskCost(pm, task, cost_variant);
  for (const auto& [name, value] : ParseAssignments(param_args)) cost->SetParameter(name, value);
  std::unique_ptr<mpc_server::Planner> planner =
      mpc_server::MakePlanner(planner_name, pm, ParseAssignments(setting_args));
  const int robot_root = m->body_rootid[mj_name2id(m, mjOBJ_BODY, "pelvis")];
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
    for (int k = 0; k < plan_every; ++k) {
      simulation.Step();
      const double ratio = MaxFrictionRatio(m, d, robot_root);
      means.friction_max = std::max(means.friction_max, ratio);
      ++means.physics_steps;
      if (ratio > friction_watch) ++means.steps_over_watch;
    }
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
