#include "viewer/log_timeline.h"

#include <algorithm>
#include <cstdio>
#include <map>
#include <stdexcept>

#include "disturbances/message.h"
#include "logger/logged_scenario.h"
#include "viewer/overlay.h"

namespace hbmpc::viewer {
namespace {

// The last element whose utime is at most `utime`, or null.
template <class T>
const T* LastAtOrBefore(const std::vector<T>& v, int64_t utime) {
  auto it = std::upper_bound(v.begin(), v.end(), utime,
                             [](int64_t u, const T& m) { return u < m.utime; });
  return it == v.begin() ? nullptr : &*(it - 1);
}

template <class T>
void SortByUtime(std::vector<T>* v) {
  std::stable_sort(v->begin(), v->end(), [](const T& a, const T& b) { return a.utime < b.utime; });
}

}  // namespace

LogTimeline::LogTimeline(const logger::DecodedLog& log, const std::string& source)
    : source_(source) {
  std::map<int64_t, int> states_per_episode;
  // The sim's states only: an estimator's, logged beside them, are drawn by nobody.
  auto truth = [](const hbmpc_msgs::robot_state_t* s) {
    return s && s->source == hbmpc_msgs::robot_state_t::SOURCE_SIM_TRUTH;
  };
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<hbmpc_msgs::robot_state_t>(&e.message); truth(s)) {
      ++states_per_episode[s->episode_id];
    }
  }
  if (states_per_episode.empty()) {
    throw std::runtime_error(
        source + ": the log holds no robot states (channel HBMPC_STATE): " + "nothing to draw");
  }
  episode_id_ = std::max_element(states_per_episode.begin(), states_per_episode.end(),
                                 [](const auto& a, const auto& b) { return a.second < b.second; })
                    ->first;
  for (const auto& e : log.events) {
    if (const auto* s = std::get_if<hbmpc_msgs::robot_state_t>(&e.message)) {
      if (truth(s) && s->episode_id == episode_id_) states_.push_back(*s);
    } else if (const auto* st = std::get_if<hbmpc_msgs::episode_status_t>(&e.message)) {
      if (st->episode_id == episode_id_) statuses_.push_back(*st);
    } else if (const auto* p = std::get_if<hbmpc_msgs::plan_t>(&e.message)) {
      if (p->episode_id == episode_id_) plans_.push_back(*p);
    } else if (const auto* ps = std::get_if<hbmpc_msgs::planner_status_t>(&e.message)) {
      planner_statuses_.push_back(*ps);
    } else if (const auto* d = std::get_if<hbmpc_msgs::disturbance_t>(&e.message)) {
      if (d->episode_id == episode_id_ && disturbances::CheckMessage(*d).empty()) {
        disturbances_.push_back(*d);
      }
    }
  }
  // The sim may repeat a state (lockstep resends): keep one per physics step, in time order.
  std::stable_sort(states_.begin(), states_.end(),
                   [](const auto& a, const auto& b) { return a.physics_step < b.physics_step; });
  states_.erase(
      std::unique(states_.begin(), states_.end(),
                  [](const auto& a, const auto& b) { return a.physics_step == b.physics_step; }),
      states_.end());
  SortByUtime(&statuses_);
  SortByUtime(&planner_statuses_);
  SortByUtime(&plans_);
  SortByUtime(&disturbances_);

  try {
    if (const auto scenario = logger::LoggedScenario(log)) {
      scene_ = !scenario->scene.empty() ? scenario->scene : scenario->task;
    }
  } catch (const std::exception&) {
    // A configuration this build cannot read (an older or newer key) still leaves the episode
    // status to name the task.
  }
  if (scene_.empty() && !statuses_.empty()) scene_ = statuses_.front().task;
}

Moment LogTimeline::At(double t) const {
  // Sim times are multiples of the timestep: allow for their rounding.
  constexpr double kSlack = 1e-9;
  if (t < start_time() - kSlack || t > end_time() + kSlack) {
    char text[128];
    std::snprintf(text, sizeof(text), "time %g s is outside the episode's [%.3f, %.3f] s", t,
                  start_time(), end_time());
    throw std::runtime_error(source_ + ": " + text);
  }
  auto it = std::upper_bound(states_.begin(), states_.end(), t + kSlack,
                             [](double x, const auto& s) { return x < s.time; });
  const hbmpc_msgs::robot_state_t& state = it == states_.begin() ? states_.front() : *(it - 1);
  Moment m;
  m.state = &state;
  m.status = LastAtOrBefore(statuses_, state.utime);
  m.planner_status = LastAtOrBefore(planner_statuses_, state.utime);
  m.plan = LastAtOrBefore(plans_, state.utime);
  // The real-time factor over the last second of sim time (or what there is of it).
  auto first = std::lower_bound(states_.begin(), states_.end(), state.time - 1.0,
                                [](const auto& s, double x) { return s.time < x; });
  m.realtime_factor = RealtimeFactor(*first, state);
  return m;
}

}  // namespace hbmpc::viewer
