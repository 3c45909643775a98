#include "logger/resim.h"

#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "bus/bus.h"
#include "bus/clock.h"
#include "disturbances/spec_json.h"
#include "launcher/child_process.h"
#include "logger/csv_table.h"
#include "logger/logged_scenario.h"

namespace hbmpc::logger {
namespace {

using hbmpc_msgs::episode_command_t;
using hbmpc_msgs::plan_t;
using hbmpc_msgs::robot_state_t;

// What the logged run did at one lockstep boundary.
struct Boundary {
  std::vector<const episode_command_t*> commands;  // SET_TARGET sent while the sim waited here
  std::vector<const plan_t*> plans;                // plans answering the boundary state
};

struct LoggedEpisode {
  const episode_command_t* reset = nullptr;
  std::map<int64_t, const robot_state_t*> states;  // first logged state at each physics step
  std::map<int64_t, Boundary> boundaries;          // by physics step
  int plan_every = 0;
  int publish_every = 0;
  int64_t last_step = -1;
  int64_t off_boundary_plans = 0;
};

int MinPositiveStep(const std::vector<int64_t>& steps, int fallback) {
  int64_t best = 0;
  for (size_t i = 1; i < steps.size(); ++i) {
    const int64_t d = steps[i] - steps[i - 1];
    if (d > 0 && (best == 0 || d < best)) best = d;
  }
  return best > 0 ? static_cast<int>(best) : fallback;
}

std::string Collect(const DecodedLog& log, LoggedEpisode* ep) {
  for (const auto& e : log.events) {
    if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->command == episode_command_t::RESET) {
        ep->reset = c;
        break;
      }
    }
  }
  if (!ep->reset) return "the log has no RESET episode command";
  const int64_t id = ep->reset->episode_id;
  std::map<int64_t, int64_t> boundary_of_state_seq;  // logged awaiting state seq -> its step
  std::vector<int64_t> all_steps, awaiting_steps;
  int64_t current_step = -1;
  std::vector<int64_t> off_boundary;  // seqs of plans answering states between boundaries
  std::set<int64_t> applied;          // seqs of plans the logged sim stepped under
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<robot_state_t>(&e.message)) {
      if (s->episode_id != id) continue;
      // The sim's states are what a fresh sim reproduces; an estimator's are not the sim's.
      if (s->source != robot_state_t::SOURCE_SIM_TRUTH) continue;
      ep->states.emplace(s->physics_step, s);
      applied.insert(s->applied_plan_seq);
      if (all_steps.empty() || all_steps.back() != s->physics_step)
        all_steps.push_back(s->physics_step);
      if (s->awaiting_plan && !boundary_of_state_seq.count(s->seq)) {
        boundary_of_state_seq[s->seq] = s->physics_step;
        ep->boundaries[s->physics_step];
        if (awaiting_steps.empty() || awaiting_steps.back() != s->physics_step) {
          awaiting_steps.push_back(s->physics_step);
        }
      }
      current_step = std::max(current_step, s->physics_step);
      // The last boundary, not the last state: after the task manager's final acknowledgement the
      // sim may take one more step before its STOP arrives (timing, not physics).
      if (s->awaiting_plan) ep->last_step = std::max(ep->last_step, s->physics_step);
    } else if (const auto* p = std::get_if<plan_t>(&e.message)) {
      if (p->episode_id != id) continue;
      const auto it = boundary_of_state_seq.find(p->answers_state_seq);
      if (it == boundary_of_state_seq.end()) {
        off_boundary.push_back(p->seq);
      } else {
        ep->boundaries[it->second].plans.push_back(p);
      }
    } else if (const auto* c = std::get_if<episode_command_t>(&e.message)) {
      if (c->episode_id == id && c->command == episode_command_t::SET_TARGET && current_step >= 0) {
        ep->boundaries[current_step].commands.push_back(c);
      }
    }
  }
  if (ep->last_step < 0) return "the log has no lockstep boundary state of the episode it reset";
  // A planner answering the state a RESET publishes is harmless: the boundary plan supersedes it
  // before the first step. Only plans the sim actually stepped under must be replayed.
  for (int64_t seq : off_boundary) ep->off_boundary_plans += applied.count(seq) ? 1 : 0;
  ep->plan_every = MinPositiveStep(awaiting_steps, 10);
  // States after the last boundary (the step the sim may take before its STOP arrives, published
  // when it stops) say nothing about the publishing cadence.
  std::erase_if(all_steps, [&](int64_t step) { return step > ep->last_step; });
  ep->publish_every = MinPositiveStep(all_steps, ep->plan_every);
  return "";
}

// "" when bit for bit equal, else which element differs.
std::string CompareArray(const char* name, const double* a, size_t na, const double* b, size_t nb) {
  if (na != nb)
    return std::string(name) + ": " + std::to_string(na) + " vs " + std::to_string(nb) +
           " elements";
  for (size_t i = 0; i < na; ++i) {
    if (std::memcmp(&a[i], &b[i], sizeof(double)) != 0) {
      return std::string(name) + "[" + std::to_string(i) + "]: logged " + FormatDouble(a[i]) +
             ", re-simulated " + FormatDouble(b[i]);
    }
  }
  return "";
}

std::string CompareStates(const robot_state_t& logged, const robot_state_t& now) {
  std::string d = CompareArray("time", &logged.time, 1, &now.time, 1);
  if (d.empty())
    d = CompareArray("qpos", logged.qpos.data(), logged.qpos.size(), now.qpos.data(),
                     now.qpos.size());
  if (d.empty())
    d = CompareArray("qvel", logged.qvel.data(), logged.qvel.size(), now.qvel.data(),
                     now.qvel.size());
  if (d.empty())
    d = CompareArray("act", logged.act.data(), logged.act.size(), now.act.data(), now.act.size());
  if (d.empty())
    d = CompareArray("ctrl", logged.ctrl.data(), logged.ctrl.size(), now.ctrl.data(),
                     now.ctrl.size());
  if (d.empty() && logged.mocap_pos.size() != now.mocap_pos.size())
    d = "mocap: different body counts";
  for (size_t i = 0; d.empty() && i < logged.mocap_pos.size(); ++i) {
    d = CompareArray("mocap_pos", logged.mocap_pos[i].data(), 3, now.mocap_pos[i].data(), 3);
    if (d.empty())
      d = CompareArray("mocap_quat", logged.mocap_quat[i].data(), 4, now.mocap_quat[i].data(), 4);
  }
  if (d.empty()) {
    d = CompareArray("sensordata", logged.sensordata.data(), logged.sensordata.size(),
                     now.sensordata.data(), now.sensordata.size());
  }
  return d.empty() ? d : "physics step " + std::to_string(now.physics_step) + ": " + d;
}

}  // namespace

ResimResult Resim(const DecodedLog& log, const ResimOptions& o) {
  ResimResult result;
  LoggedEpisode ep;
  result.message = Collect(log, &ep);
  if (!result.message.empty()) return result;
  if (ep.off_boundary_plans > 0) {
    result.message = std::to_string(ep.off_boundary_plans) +
                     " logged plans answer states between boundaries (not a lockstep run?): their "
                     "timing cannot be replayed";
    return result;
  }
  std::string scene = ep.reset->task;
  const auto scenario = LoggedScenario(log);
  if (scenario && !scenario->scene.empty()) scene = scenario->scene;
  const int64_t id = ep.reset->episode_id;

  bus::Bus bus(o.lcm_url);
  std::deque<robot_state_t> incoming;
  bool sim_up = false;
  bus.Subscribe<robot_state_t>(
      o.channels.state, "state",
      [&](const robot_state_t& s) {
        if (s.episode_id == id) incoming.push_back(s);
      },
      100000);
  bus.Subscribe<hbmpc_msgs::heartbeat_t>(o.channels.heartbeat, "heartbeat",
                                         [&](const hbmpc_msgs::heartbeat_t& h) {
                                           if (h.process == "sim_server") sim_up = true;
                                         });
  std::vector<std::string> argv = {o.sim_server,
                                   "--lcm-url",
                                   o.lcm_url,
                                   "--scene",
                                   scene,
                                   "--clock",
                                   "lockstep",
                                   "--plan-every",
                                   std::to_string(ep.plan_every),
                                   "--publish-every",
                                   std::to_string(ep.publish_every),
                                   "--wait-for-episode-status"};
  // The logged run's disturbances, drawn again from the logged RESET's seed: the same pushes at
  // the same steps, as hbmpc run passed them.
  if (scenario && !scenario->disturbances.IsEmpty()) {
    argv.push_back("--disturbances");
    argv.push_back(disturbances::Describe(scenario->disturbances).dump());
  }
  launcher::Process sim(argv, o.sim_log);
  const double deadline = bus::MonotonicSeconds() + o.timeout_s;
  auto timed_out = [&] { return bus::MonotonicSeconds() > deadline; };
  while (!sim_up) {
    if (timed_out() || !sim.Running()) {
      result.message = "sim_server did not come up; see " + o.sim_log;
      return result;
    }
    bus.HandleFor(0.05);
  }
  episode_command_t reset = *ep.reset;
  double reset_sent = -1e300;
  bool started = false;
  int64_t last_seq = -1;
  while (true) {
    if (timed_out()) {
      result.message = "timed out at physics step " + std::to_string(result.last_physics_step);
      break;
    }
    if (!sim.Running()) {
      result.message = "sim_server exited; see " + o.sim_log;
      break;
    }
    if (!started && bus::MonotonicSeconds() - reset_sent > 1.0) {
      bus.Publish(o.channels.episode_command, &reset);
      reset_sent = bus::MonotonicSeconds();
    }
    bus.HandleFor(0.02);
    bool done = false;
    while (!incoming.empty() && !done && result.message.empty()) {
      const robot_state_t s = std::move(incoming.front());
      incoming.pop_front();
      if (s.seq <= last_seq) continue;  // a lockstep re-send
      last_seq = s.seq;
      const auto logged = ep.states.find(s.physics_step);
      if (logged == ep.states.end()) {
        result.message = "physics step " + std::to_string(s.physics_step) + " is not in the log";
        break;
      }
      result.message = CompareStates(*logged->second, s);
      if (!result.message.empty()) break;
      ++result.states_compared;
      result.last_physics_step = s.physics_step;
      if (!started) {
        episode_command_t start = reset;
        start.command = episode_command_t::START;
        bus.Publish(o.channels.episode_command, &start);
        started = true;
        continue;
      }
      if (!s.awaiting_plan) continue;
      if (s.physics_step >= ep.last_step) {
        done = true;
        break;
      }
      const auto boundary = ep.boundaries.find(s.physics_step);
      if (boundary == ep.boundaries.end() || boundary->second.plans.empty()) {
        result.message = "the log has no plan answering the boundary at physics step " +
                         std::to_string(s.physics_step);
        break;
      }
      for (const episode_command_t* c : boundary->second.commands) {
        episode_command_t copy = *c;
        bus.Publish(o.channels.episode_command, &copy);
      }
      for (const plan_t* p : boundary->second.plans) {
        plan_t copy = *p;
        copy.answers_state_seq = s.seq;
        bus.Publish(o.channels.plan, &copy);
      }
      hbmpc_msgs::episode_status_t ack{};
      ack.utime = s.utime;
      ack.episode_id = id;
      ack.state_seq = s.seq;
      ack.phase = hbmpc_msgs::episode_status_t::PHASE_RUNNING;
      bus.Publish(o.channels.episode_status, &ack);
      ++result.boundaries_answered;
    }
    if (done) {
      result.reproduced = true;
      result.message = "reproduced " + std::to_string(result.states_compared) +
                       " states bit for bit up to physics step " +
                       std::to_string(result.last_physics_step);
      break;
    }
    if (!result.message.empty()) break;
  }
  sim.Stop();
  return result;
}

}  // namespace hbmpc::logger
