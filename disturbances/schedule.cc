#include "disturbances/schedule.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

#include "random/rng.h"

namespace hbmpc::disturbances {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

void Finite(const std::string& key, double v) {
  if (!std::isfinite(v)) throw DisturbanceError(key + ": got " + Num(v) + "; must be finite");
}

void Positive(const std::string& key, double v, const char* unit) {
  if (!(std::isfinite(v) && v > 0)) {
    throw DisturbanceError(key + ": got " + Num(v) + "; allowed: (0, inf) " + unit);
  }
}

void NonNegative(const std::string& key, double v, const char* unit) {
  if (!(std::isfinite(v) && v >= 0)) {
    throw DisturbanceError(key + ": got " + Num(v) + "; allowed: [0, inf) " + unit);
  }
}

void CheckEvery(const std::string& key, const Interval& every) {
  if (!(std::isfinite(every.lo) && std::isfinite(every.hi) && every.lo > 0 &&
        every.lo <= every.hi)) {
    throw DisturbanceError(key + ": got [" + Num(every.lo) + ", " + Num(every.hi) +
                           "]; allowed: [lo, hi] s with 0 < lo <= hi");
  }
}

void CheckBodyName(const std::string& key, const std::string& body) {
  if (body.empty()) throw DisturbanceError(key + ": missing; name a body, e.g. pelvis");
}

int BodyId(const mjModel* m, const std::string& key, const std::string& body) {
  const int id = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (id <= 0) {
    std::string names;
    for (int b = 1; b < m->nbody; ++b) {
      names += (names.empty() ? "" : ", ") + std::string(mj_id2name(m, mjOBJ_BODY, b));
    }
    throw DisturbanceError(key + ": '" + body + "' is not a body of the model; allowed: " + names);
  }
  return id;
}

// The dof address of the body's free joint, or throws.
int FreeDof(const mjModel* m, const std::string& key, int body) {
  for (int j = m->body_jntadr[body]; j >= 0 && j < m->body_jntadr[body] + m->body_jntnum[body];
       ++j) {
    if (m->jnt_type[j] == mjJNT_FREE) return m->jnt_dofadr[j];
  }
  throw DisturbanceError(key + ": body '" + std::string(mj_id2name(m, mjOBJ_BODY, body)) +
                         "' has no free joint; a velocity kick acts on a floating base (pelvis)");
}

double Norm(const std::array<double, 3>& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

double Draw(random::Rng& rng, double lo, double hi) { return lo == hi ? lo : rng.Uniform(lo, hi); }

}  // namespace

int64_t StepAt(double t, double timestep) {
  const double steps = t / timestep;
  const double nearest = std::round(steps);
  if (std::abs(steps - nearest) <= 1e-9) return static_cast<int64_t>(nearest);
  return static_cast<int64_t>(std::ceil(steps));
}

int64_t StepsFor(double duration, double timestep) {
  return std::max<int64_t>(1, std::llround(duration / timestep));
}

void Validate(const DisturbanceSpec& spec) {
  for (size_t i = 0; i < spec.pushes.size(); ++i) {
    const ScheduledPush& p = spec.pushes[i];
    const std::string key = "pushes[" + std::to_string(i) + "]";
    NonNegative(key + ".at", p.at, "s of sim time");
    CheckBodyName(key + ".body", p.body);
    for (double f : p.force) Finite(key + ".force", f);
    Positive(key + ".duration", p.duration, "s");
  }
  if (spec.random_pushes) {
    const RandomPushes& r = *spec.random_pushes;
    CheckEvery("random_pushes.every", r.every);
    Positive("random_pushes.impulse", r.impulse, "N s");
    Positive("random_pushes.duration", r.duration, "s");
    if (r.every.lo < r.duration) {
      throw DisturbanceError("random_pushes.every: lo " + Num(r.every.lo) +
                             " s is shorter than duration " + Num(r.duration) +
                             " s; pushes of one stream must not overlap");
    }
    CheckBodyName("random_pushes.body", r.body);
    NonNegative("random_pushes.start", r.start, "s");
  }
  if (spec.velocity_kicks) {
    const VelocityKicks& k = *spec.velocity_kicks;
    CheckEvery("velocity_kicks.every", k.every);
    NonNegative("velocity_kicks.max_dv_xy", k.max_dv_xy, "m/s");
    NonNegative("velocity_kicks.max_dv_z", k.max_dv_z, "m/s");
    CheckBodyName("velocity_kicks.body", k.body);
    NonNegative("velocity_kicks.start", k.start, "s");
  }
}

void Validate(const DisturbanceSpec& spec, const mjModel* m) {
  Validate(spec);
  for (size_t i = 0; i < spec.pushes.size(); ++i) {
    BodyId(m, "pushes[" + std::to_string(i) + "].body", spec.pushes[i].body);
  }
  if (spec.random_pushes) BodyId(m, "random_pushes.body", spec.random_pushes->body);
  if (spec.velocity_kicks) {
    FreeDof(m, "velocity_kicks.body", BodyId(m, "velocity_kicks.body", spec.velocity_kicks->body));
  }
}

Schedule::Schedule(const DisturbanceSpec& spec, uint64_t seed, const mjModel* m)
    : spec_(spec), timestep_(m->opt.timestep) {
  Validate(spec, m);
  const uint64_t base = random::DeriveSeed(seed, kDisturbanceStream);
  random_push_seed_ = random::DeriveSeed(base, 0);
  kick_seed_ = random::DeriveSeed(base, 1);
  for (size_t i = 0; i < spec.pushes.size(); ++i) {
    const ScheduledPush& p = spec.pushes[i];
    Disturbance d;
    d.kind = Kind::kPush;
    d.source = "pushes";
    d.source_index = static_cast<int>(i);
    d.body = p.body;
    d.body_id = mj_name2id(m, mjOBJ_BODY, p.body.c_str());
    d.start_step = StepAt(p.at, timestep_);
    d.num_steps = StepsFor(p.duration, timestep_);
    d.start_time = static_cast<double>(d.start_step) * timestep_;
    d.duration = static_cast<double>(d.num_steps) * timestep_;
    // The impulse force * duration is kept exactly over the whole steps the push acts.
    for (int k = 0; k < 3; ++k) d.force[k] = p.force[k] * p.duration / d.duration;
    d.impulse = Norm(p.force) * p.duration;
    scheduled_.push_back(d);
    pushable_bodies_.push_back(d.body_id);
  }
  if (spec.random_pushes) {
    random_push_body_ = mj_name2id(m, mjOBJ_BODY, spec.random_pushes->body.c_str());
    pushable_bodies_.push_back(random_push_body_);
    random_pushes_.next_start = spec.random_pushes->start;
  }
  if (spec.velocity_kicks) {
    kick_body_ = mj_name2id(m, mjOBJ_BODY, spec.velocity_kicks->body.c_str());
    kick_dof_ = FreeDof(m, "velocity_kicks.body", kick_body_);
    kick_mass_ = m->body_subtreemass[kick_body_];
    kicks_.next_start = spec.velocity_kicks->start;
  }
  std::sort(pushable_bodies_.begin(), pushable_bodies_.end());
  pushable_bodies_.erase(std::unique(pushable_bodies_.begin(), pushable_bodies_.end()),
                         pushable_bodies_.end());
}

Disturbance Schedule::NextRandomPush() const {
  const RandomPushes& r = *spec_.random_pushes;
  const int k = static_cast<int>(random_pushes_.events.size());
  random::Rng rng(random::DeriveSeed(random_push_seed_, static_cast<uint64_t>(k)));
  const double interval = Draw(rng, r.every.lo, r.every.hi);
  const double angle = rng.Uniform(0.0, 2.0 * std::numbers::pi);
  random_pushes_.next_start += interval;
  Disturbance d;
  d.kind = Kind::kPush;
  d.source = "random_pushes";
  d.source_index = k;
  d.body = r.body;
  d.body_id = random_push_body_;
  d.start_step = StepAt(random_pushes_.next_start, timestep_);
  d.num_steps = StepsFor(r.duration, timestep_);
  d.start_time = static_cast<double>(d.start_step) * timestep_;
  d.duration = static_cast<double>(d.num_steps) * timestep_;
  const double magnitude = r.impulse / d.duration;
  d.force = {magnitude * std::cos(angle), magnitude * std::sin(angle), 0.0};
  d.impulse = r.impulse;
  return d;
}

Disturbance Schedule::NextKick() const {
  const VelocityKicks& v = *spec_.velocity_kicks;
  const int k = static_cast<int>(kicks_.events.size());
  random::Rng rng(random::DeriveSeed(kick_seed_, static_cast<uint64_t>(k)));
  const double interval = Draw(rng, v.every.lo, v.every.hi);
  Disturbance d;
  d.delta_v[0] = Draw(rng, -v.max_dv_xy, v.max_dv_xy);
  d.delta_v[1] = Draw(rng, -v.max_dv_xy, v.max_dv_xy);
  d.delta_v[2] = Draw(rng, -v.max_dv_z, v.max_dv_z);
  kicks_.next_start += interval;
  d.kind = Kind::kKick;
  d.source = "velocity_kicks";
  d.source_index = k;
  d.body = v.body;
  d.body_id = kick_body_;
  d.start_step = StepAt(kicks_.next_start, timestep_);
  d.num_steps = 0;
  d.start_time = static_cast<double>(d.start_step) * timestep_;
  d.impulse = kick_mass_ * Norm(d.delta_v);
  return d;
}

void Schedule::ExtendTo(int64_t step) const {
  // A random push acts until start + num_steps - 1, so generate until one starts after `step`.
  if (spec_.random_pushes) {
    while (random_pushes_.events.empty() || random_pushes_.events.back().start_step <= step) {
      random_pushes_.events.push_back(NextRandomPush());
    }
  }
  if (spec_.velocity_kicks) {
    while (kicks_.events.empty() || kicks_.events.back().start_step <= step) {
      kicks_.events.push_back(NextKick());
    }
  }
}

std::vector<Disturbance> Schedule::StartingBetween(int64_t first_step, int64_t last_step) const {
  ExtendTo(last_step);
  std::vector<Disturbance> out;
  auto take = [&](const std::vector<Disturbance>& events) {
    for (const Disturbance& d : events) {
      if (d.start_step >= first_step && d.start_step <= last_step) out.push_back(d);
    }
  };
  take(scheduled_);
  take(random_pushes_.events);
  take(kicks_.events);
  // Ties keep the order above (scheduled, random pushes, kicks); stable for a given spec.
  std::stable_sort(out.begin(), out.end(), [](const Disturbance& a, const Disturbance& b) {
    return a.start_step < b.start_step;
  });
  return out;
}

StepEffects Schedule::At(int64_t step) const {
  ExtendTo(step);
  StepEffects effects;
  for (int body : pushable_bodies_) effects.forces.push_back({body, {0.0, 0.0, 0.0}});
  auto add = [&](const Disturbance& d) {
    if (d.ActiveAt(step)) {
      auto it = std::find_if(effects.forces.begin(), effects.forces.end(),
                             [&](const BodyForce& f) { return f.body_id == d.body_id; });
      for (int k = 0; k < 3; ++k) it->force[k] += d.force[k];
    }
    if (d.kind == Kind::kKick && d.start_step == step) effects.kicks.push_back(d);
  };
  for (const Disturbance& d : scheduled_) add(d);
  for (const Disturbance& d : random_pushes_.events) add(d);
  for (const Disturbance& d : kicks_.events) add(d);
  effects.started = StartingBetween(step, step);
  return effects;
}

StepEffects Schedule::Apply(int64_t step, mjData* d) const {
  StepEffects effects = At(step);
  for (const BodyForce& f : effects.forces) {
    mjtNum* row = d->xfrc_applied + 6 * f.body_id;
    for (int k = 0; k < 3; ++k) {
      row[k] = f.force[k];
      row[3 + k] = 0.0;
    }
  }
  for (const Disturbance& kick : effects.kicks) {
    for (int k = 0; k < 3; ++k) d->qvel[kick_dof_ + k] += kick.delta_v[k];
  }
  return effects;
}

}  // namespace hbmpc::disturbances
