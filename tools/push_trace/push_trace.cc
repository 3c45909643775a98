// push_trace: one Push episode in a single process (sim, planner and scorer wired directly, the
// lockstep order of the real stack) that writes, per protocol step, where the hands, the box, the
// target and the torso are. It exists to see *why* an episode scores what it scores; the scores
// it prints must equal `hbmpc run` lockstep scores for the same settings.

#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "costs/task_cost.h"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/model.h"
#include "mpc_server/planner_factory.h"
#include "mpc_server/state_message.h"
#include "mpc_server/thread_pool.h"
#include "plan/plan_message.h"
#include "sim_server/simulation.h"
#include "task_manager/episode.h"
#include "task_manager/protocol.h"

namespace {

using namespace hbmpc;

std::map<std::string, double> ParsePairs(const std::vector<std::string>& pairs) {
  std::map<std::string, double> out;
  for (const std::string& p : pairs) {
    const size_t eq = p.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("expected name=value, got " + p);
    out[p.substr(0, eq)] = std::stod(p.substr(eq + 1));
  }
  return out;
}

const double* SitePos(const mjModel* m, const mjData* d, const char* name) {
  return d->site_xpos + 3 * model::RequireId(m, mjOBJ_SITE, name);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"One in-process Push episode with a per-step trace"};
  std::string scene = "push", planner_name = "sampling", cost_variant = "shaped";
  std::string protocol_name = "humanoidbench", trace_path;
  uint64_t seed = 0;
  int plan_every = 10, iterations = 1, threads = 2;
  double episode_seconds = 0;
  std::vector<std::string> settings_pairs, cost_pairs;
  app.add_option("--scene", scene);
  app.add_option("--planner", planner_name);
  app.add_option("--cost", cost_variant);
  app.add_option("--protocol", protocol_name);
  app.add_option("--episode-seconds", episode_seconds);
  app.add_option("--seed", seed);
  app.add_option("--plan-every", plan_every);
  app.add_option("--iterations", iterations);
  app.add_option("--threads", threads);
  app.add_option("--setting", settings_pairs, "planner setting name=value");
  app.add_option("--cost-param", cost_pairs, "cost parameter name=value");
  app.add_option("--trace", trace_path, "CSV file for the per-step trace");
  CLI11_PARSE(app, argc, argv);

  model::ModelPtr model = model::LoadModel(model::ResolveScene(scene));
  const mjModel* m = model.get();
  task_manager::EpisodeConfig episode_config;
  episode_config.task = rewards::TaskKind::kPush;
  episode_config.seed = seed;
  episode_config.protocol =
      task_manager::MakeProtocol(task_manager::ParseProtocol(protocol_name), episode_config.task,
                                 m->opt.timestep, episode_seconds, 0);
  task_manager::Episode episode(m, episode_config);

  sim_server::Simulation simulation(model::LoadModel(model::ResolveScene(scene)));
  sim_server::ResetRequest reset;
  reset.episode_id = 1;
  reset.seed = seed;
  reset.target = episode.target();
  simulation.Reset(reset);

  auto cost = costs::MakeTaskCost(m, "push", cost_variant);
  for (const auto& [name, value] : ParsePairs(cost_pairs)) cost->SetParameter(name, value);
  auto planner = mpc_server::MakePlanner(planner_name, m, ParsePairs(settings_pairs));
  planner->SetCost(cost.get());
  planner->Reset();
  mpc_server::ThreadPool pool(threads);

  FILE* trace = trace_path.empty() ? nullptr : std::fopen(trace_path.c_str(), "w");
  if (trace) {
    std::fprintf(trace,
                 "step,time,reward,goal_dist,hand_dist,box_x,box_y,box_z,target_x,target_y,"
                 "target_z,lhand_x,lhand_y,lhand_z,rhand_x,rhand_y,rhand_z,pelvis_x,pelvis_y,"
                 "pelvis_z,torso_z,plan_return\n");
  }

  hbmpc_msgs::robot_state_t state;
  hbmpc_msgs::plan_t plan_msg{};
  mpc_server::PlannerState planner_state;
  plan::Plan plan;
  int64_t state_seq = 0, plan_seq = 0;
  double plan_return = 0;
  const int cadence = episode_config.protocol.physics_steps_per_reward;
  while (!episode.ended()) {
    if (simulation.physics_step() % plan_every == 0) {
      simulation.FillState(&state);
      state.seq = state_seq++;
      if (state.nmocap > 0) cost->SetTarget(state.mocap_pos[0].data());
      mpc_server::FromStateMessage(state, &planner_state);
      planner->SetState(planner_state);
      for (int i = 0; i < iterations; ++i) planner->Iterate(&pool);
      plan_return = planner->stats().total_return;
      planner->GetPlan(&plan);
      plan::ToMessage(plan, &plan_msg);
      plan_msg.seq = plan_seq++;
      plan_msg.answers_state_seq = state.seq;
      plan_msg.model_fingerprint = simulation.fingerprint();
      plan_msg.episode_id = 1;
      const sim_server::PlanDecision decision = simulation.OfferPlan(plan_msg);
      if (!decision.accepted) {
        std::fprintf(stderr, "plan rejected: %s %s\n", decision.reason.c_str(),
                     decision.detail.c_str());
        return 1;
      }
    }
    if (!simulation.Step()) {
      std::fprintf(stderr, "simulation diverged: %s\n", simulation.divergence_reason().c_str());
      return 1;
    }
    if (simulation.physics_step() % cadence != 0) continue;
    simulation.FillState(&state);
    const auto update = episode.OnState(state.physics_step, state.time, state.qpos, state.qvel,
                                        state.sensordata, state.ctrl);
    if (update.respawned_target) simulation.SetTarget(*update.respawned_target);
    if (!trace) continue;
    const mjData* d = simulation.data();
    const double* box = d->xpos + 3 * model::RequireId(m, mjOBJ_BODY, "box");
    const double* lhand = SitePos(m, d, "left_hand");
    const double* rhand = SitePos(m, d, "right_hand");
    const double* torso = d->xpos + 3 * model::RequireId(m, mjOBJ_BODY, "torso_link");
    const auto& target = episode.target();
    const auto& last = episode.last();
    std::fprintf(trace,
                 "%lld,%.3f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,"
                 "%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f\n",
                 static_cast<long long>(episode.env_step()), d->time, last.reward,
                 std::hypot(box[0] - target[0], box[1] - target[1], box[2] - target[2]),
                 std::hypot(lhand[0] - box[0], lhand[1] - box[1], lhand[2] - box[2]), box[0],
                 box[1], box[2], target[0], target[1], target[2], lhand[0], lhand[1], lhand[2],
                 rhand[0], rhand[1], rhand[2], d->qpos[0], d->qpos[1], d->qpos[2], torso[2],
                 plan_return);
  }
  if (trace) std::fclose(trace);
  std::printf(
      "{\"seed\": %llu, \"score\": %.3f, \"env_steps\": %lld, \"ended_by\": \"%s\", "
      "\"targets_reached\": %d, \"fell\": %s}\n",
      static_cast<unsigned long long>(seed), episode.score(),
      static_cast<long long>(episode.env_step()), task_manager::EndedByName(episode.ended_by()),
      episode.targets_reached(), episode.fell() ? "true" : "false");
  return 0;
}
