#include "mpc_server/planner_factory.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include "mpc_server/ilqg/ilqg.h"
#include "mpc_server/sampling/sampling_planner.h"

namespace hbmpc::mpc_server {
namespace {

template <class Settings>
using Setters = std::map<std::string, std::function<void(Settings*, double)>>;

int AsInt(const std::string& name, double v) {
  if (v != std::floor(v)) throw std::invalid_argument("setting " + name + " must be an integer");
  return static_cast<int>(v);
}

// An on/off setting given as an integer (non-zero: on), its name written once.
template <class Settings>
typename Setters<Settings>::value_type Flag(const std::string& name, bool Settings::*field) {
  return {name, [name, field](Settings* s, double v) { s->*field = AsInt(name, v) != 0; }};
}

template <class Settings>
Settings Apply(const std::string& planner, const Setters<Settings>& setters,
               const std::map<std::string, double>& values) {
  Settings settings;
  for (const auto& [name, value] : values) {
    const auto it = setters.find(name);
    if (it == setters.end()) {
      std::string allowed;
      for (const auto& [known, unused] : setters) allowed += (allowed.empty() ? "" : ", ") + known;
      throw std::invalid_argument("planner " + planner + " has no setting '" + name +
                                  "' (allowed: " + allowed + ")");
    }
    it->second(&settings, value);
  }
  return settings;
}

}  // namespace

std::unique_ptr<Planner> MakePlanner(const std::string& name, const mjModel* model,
                                     const std::map<std::string, double>& settings) {
  if (name == "ilqg") {
    using S = ilqg::IlqgSettings;
    const Setters<S> setters = {
        {"horizon", [](S* s, double v) { s->horizon = v; }},
        {"planning_timestep", [](S* s, double v) { s->planning_timestep = v; }},
        {"derivative_skip",
         [](S* s, double v) { s->derivative_skip = AsInt("derivative_skip", v); }},
        Flag<S>("contact_knots", &S::contact_knots),
        Flag<S>("end_link_contacts", &S::end_link_contacts),
        {"num_step_sizes", [](S* s, double v) { s->num_step_sizes = AsInt("num_step_sizes", v); }},
        {"min_step_size", [](S* s, double v) { s->min_step_size = v; }},
        {"max_step_size", [](S* s, double v) { s->max_step_size = v; }},
        {"regularization_initial", [](S* s, double v) { s->regularization_initial = v; }},
        {"regularization_factor", [](S* s, double v) { s->regularization_factor = v; }},
        {"regularization_min", [](S* s, double v) { s->regularization_min = v; }},
        {"regularization_max", [](S* s, double v) { s->regularization_max = v; }},
        {"max_regularization_retries",
         [](S* s, double v) {
           s->max_regularization_retries = AsInt("max_regularization_retries", v);
         }},
        {"finite_difference_eps", [](S* s, double v) { s->finite_difference_eps = v; }},
        {"feedback_horizon", [](S* s, double v) { s->feedback_horizon = v; }},
        {"gain_horizon", [](S* s, double v) { s->gain_horizon = v; }},
    };
    return std::make_unique<ilqg::Ilqg>(model, Apply(name, setters, settings));
  }
  if (name == "sampling") {
    using S = sampling::SamplingSettings;
    const Setters<S> setters = {
        {"horizon", [](S* s, double v) { s->horizon = v; }},
        {"planning_timestep", [](S* s, double v) { s->planning_timestep = v; }},
        {"num_knots", [](S* s, double v) { s->num_knots = AsInt("num_knots", v); }},
        {"interpolation",
         [](S* s, double v) {
           const int i = AsInt("interpolation", v);
           if (i < 0 || i > 2) throw std::invalid_argument("interpolation is 0, 1 or 2");
           s->interpolation = static_cast<plan::Interpolation>(i);
         }},
        {"num_candidates", [](S* s, double v) { s->num_candidates = AsInt("num_candidates", v); }},
        {"noise_std", [](S* s, double v) { s->noise_std = v; }},
        Flag<S>("absolute_noise", &S::absolute_noise),
        {"seed", [](S* s, double v) { s->seed = static_cast<uint64_t>(AsInt("seed", v)); }},
        Flag<S>("end_link_contacts", &S::end_link_contacts),
    };
    return std::make_unique<sampling::SamplingPlanner>(model, Apply(name, setters, settings));
  }
  throw std::invalid_argument("planner '" + name + "' is not one of ilqg, sampling");
}

}  // namespace hbmpc::mpc_server
