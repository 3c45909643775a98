#pragma once
// Disturbances of the plant: scheduled pushes, random pushes and velocity kicks (legged_gym's
// push_robots), all seeded, resolved against the sim's model and timestep into whole physics
// steps. `Schedule::At(step)` says what to apply at a physics step and which disturbances start
// there (to publish); `Schedule::Apply` writes it into mjData. README.md in this folder documents
// the conventions, units and the rounding of durations.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::disturbances {

// Thrown for a bad value; what() names the key ("pushes[1].duration", "random_pushes.every").
class DisturbanceError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

struct Interval {
  double lo = 0.0;  // s
  double hi = 0.0;  // s
};

// A force on a body's centre of mass from `at` for `duration` (impulse force * duration).
struct ScheduledPush {
  double at = 0.0;  // s of sim time since the reset
  std::string body = "pelvis";
  std::array<double, 3> force = {0.0, 0.0, 0.0};  // N, world frame
  double duration = 0.1;                          // s
};

// Pushes of a fixed impulse in a uniformly random horizontal direction; the time from one start to
// the next (and from `start` to the first) is uniform on `every`.
struct RandomPushes {
  Interval every;
  double impulse = 0.0;   // N s
  double duration = 0.1;  // s; the force is impulse / duration
  std::string body = "pelvis";
  double start = 0.0;  // s
};

// legged_gym's push_robots: at intervals uniform on `every` (legged_gym: a fixed 15 s, i.e.
// lo == hi), delta_v uniform on [-max_dv_xy, max_dv_xy] per horizontal axis (legged_gym: 1 m/s)
// and on [-max_dv_z, max_dv_z] vertically, added to the body's free-joint linear velocity.
struct VelocityKicks {
  Interval every;
  double max_dv_xy = 0.0;  // m/s
  double max_dv_z = 0.0;   // m/s
  std::string body = "pelvis";
  double start = 0.0;  // s
};

struct DisturbanceSpec {
  std::vector<ScheduledPush> pushes;
  std::optional<RandomPushes> random_pushes;
  std::optional<VelocityKicks> velocity_kicks;

  bool IsEmpty() const { return pushes.empty() && !random_pushes && !velocity_kicks; }
};

// Values only (signs, finiteness, intervals); throws DisturbanceError naming the key.
void Validate(const DisturbanceSpec& spec);
// Also: every body exists in the model, a kicked body has a free joint.
void Validate(const DisturbanceSpec& spec, const mjModel* m);

enum class Kind { kPush = 1, kKick = 2 };  // the values of disturbance_t's PUSH and KICK

// One disturbance as the sim applies it.
struct Disturbance {
  Kind kind = Kind::kPush;
  std::string source;    // "pushes", "random_pushes", "velocity_kicks"
  int source_index = 0;  // its place in `pushes`, or the stream's count from 0
  std::string body;
  int body_id = -1;
  int64_t start_step = 0;   // physics step (from the reset) at whose start it begins
  int64_t num_steps = 0;    // push: steps the force acts (>= 1); kick: 0
  double start_time = 0.0;  // s, start_step * timestep
  double duration = 0.0;    // s, num_steps * timestep
  std::array<double, 3> force = {0.0, 0.0, 0.0};    // N, world frame, at the body's COM
  std::array<double, 3> delta_v = {0.0, 0.0, 0.0};  // m/s, world frame
  double impulse = 0.0;                             // N s (kick: subtree mass * |delta_v|)

  bool ActiveAt(int64_t step) const {
    return kind == Kind::kPush && step >= start_step && step < start_step + num_steps;
  }
};

struct BodyForce {
  int body_id = -1;
  std::array<double, 3> force = {0.0, 0.0, 0.0};  // N, world frame, sum of the active pushes
};

// What one physics step gets.
struct StepEffects {
  // One entry per body the schedule can push (zero force when no push acts), in body id order.
  std::vector<BodyForce> forces;
  // Kicks to add to qvel before this step.
  std::vector<Disturbance> kicks;
  // Disturbances (pushes and kicks) that start at this step: publish one disturbance_t each.
  std::vector<Disturbance> started;
};

class Schedule {
 public:
  // Validates against the model and resolves bodies; `seed` is the episode's. Random streams draw
  // from random::DeriveSeed(random::DeriveSeed(seed, kDisturbanceStream), stream), event k of a
  // stream from random::DeriveSeed(<stream seed>, k): independent of the plant's and the reset's
  // draws, and of how far or in which order the schedule is queried.
  Schedule(const DisturbanceSpec& spec, uint64_t seed, const mjModel* m);

  // Pure in (spec, seed, model, step): the same answer whatever was asked before. Events of the
  // random streams are generated on demand and cached, so a Schedule is not thread-safe.
  StepEffects At(int64_t step) const;

  // Applies At(step) to d before mj_step: xfrc_applied of every pushable body is set to its force
  // (torque zero), other bodies' rows are left alone; each kick adds its delta_v to the body's
  // free-joint linear velocity. Returns what it applied.
  StepEffects Apply(int64_t step, mjData* d) const;

  // Every disturbance that starts in [first_step, last_step], in start order (for tests, reports).
  std::vector<Disturbance> StartingBetween(int64_t first_step, int64_t last_step) const;

  double timestep() const { return timestep_; }

  static constexpr uint64_t kDisturbanceStream = 0x6469737475726221ull;

 private:
  struct Stream {
    std::vector<Disturbance> events;  // generated so far, in start order
    double next_start = 0.0;          // s: start of the next event to generate
  };
  void ExtendTo(int64_t step) const;
  Disturbance NextRandomPush() const;
  Disturbance NextKick() const;

  DisturbanceSpec spec_;
  double timestep_;
  uint64_t random_push_seed_;
  uint64_t kick_seed_;
  std::vector<Disturbance> scheduled_;
  std::vector<int> pushable_bodies_;  // sorted
  int random_push_body_ = -1;
  int kick_body_ = -1;
  int kick_dof_ = -1;
  double kick_mass_ = 0.0;
  mutable Stream random_pushes_;
  mutable Stream kicks_;
};

// The physics step at whose start sim time t falls: the first step k with k * timestep >= t, where
// a t within 1e-9 steps of a step boundary counts as on it (so at = 6 with dt = 0.002 is step
// 3000 however 6 / 0.002 rounds).
int64_t StepAt(double t, double timestep);
// Physics steps a push of `duration` acts for: the nearest whole number, at least 1.
int64_t StepsFor(double duration, double timestep);

}  // namespace hbmpc::disturbances
