#pragma once
// The plant is not the model: changes applied to the simulator's compiled model only (friction,
// payload, masses, servo gains, joint damping and armature, the Push box), so that a planner that
// keeps the shipped scene faces a plant that differs from its model. README.md in this folder
// documents every key, its unit and allowed range, and exactly which model fields change.
//
// None of these changes enters model::InterfaceFingerprint (sizes, names, layout, ctrl ranges,
// sensors), so plans made on the shipped scene still apply to the changed plant.

#include <mujoco/mujoco.h>

#include <array>
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace hbmpc::plant {

// Thrown for a bad value; what() names the key (e.g. "plant.friction") and the allowed range.
class PlantError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Extra mass on a robot body: a point mass at `pos` in the body frame (m), combined into the body's
// mass, centre of mass and inertia.
struct Payload {
  std::string body;
  double mass = 0.0;  // kg
  std::array<double, 3> pos = {0.0, 0.0, 0.0};
};

// The H1's servo groups for servo_gain_scale (actuators named like their joints):
//   hips   = {left,right}_hip_{yaw,roll,pitch}      (6)
//   knees  = {left,right}_knee                      (2)
//   ankles = {left,right}_ankle                     (2)
//   legs   = hips + knees + ankles                  (10)
//   torso  = torso                                  (1)
//   arms   = {left,right}_{shoulder_pitch,shoulder_roll,shoulder_yaw,elbow} (8)
//   all    = every actuator of the model
// One actuator may be scaled by one group only (legs with knees is an error).
const std::vector<std::string>& ServoGroupNames();
// The actuator names of a group ("all" gives an empty list: every actuator); throws PlantError for
// an unknown group.
const std::vector<std::string>& ServoGroupActuators(const std::string& group);

// Every key; the defaults change nothing (ApplyPlant with a default spec leaves the model
// bit-for-bit as loaded).
struct PlantSpec {
  // Sliding friction coefficient of every contact that involves a robot geom (robot-floor,
  // robot-object, robot-robot), exactly, whatever the other geom's friction.
  std::optional<double> friction;
  std::optional<Payload> payload;
  double mass_scale = 1.0;                         // every robot body's mass and inertia
  std::map<std::string, double> servo_gain_scale;  // group -> scale of kp and kv together
  double joint_damping_scale = 1.0;                // dof_damping of the robot's dofs
  double armature_scale = 1.0;                     // dof_armature of the robot's dofs
  std::optional<double> push_box_mass;             // kg, the Push scene's `box` (inertia follows)
  std::optional<double> push_box_friction;         // sliding coefficient of the box's contacts

  bool IsDefault() const;
};

// A [lo, hi] range per key; a key without a range keeps the base spec's value. Draw takes each
// value uniformly on [lo, hi) (exactly lo when lo == hi).
struct Range {
  double lo = 0.0;
  double hi = 0.0;
};
struct PlantRandomization {
  std::optional<Range> friction;
  // Payload: body fixed, mass and each coordinate of pos drawn.
  std::optional<std::string> payload_body;
  std::optional<Range> payload_mass;
  std::optional<std::array<Range, 3>> payload_pos;
  std::optional<Range> mass_scale;
  std::map<std::string, Range> servo_gain_scale;
  std::optional<Range> joint_damping_scale;
  std::optional<Range> armature_scale;
  std::optional<Range> push_box_mass;
  std::optional<Range> push_box_friction;

  bool IsEmpty() const;
};

// Checks values and ranges without a model (signs, zero scales, unknown servo groups, overlapping
// groups). Throws PlantError naming "plant.<key>" and the allowed range.
void ValidatePlantSpec(const PlantSpec& spec);
// Also checks what needs the model: the payload body is a robot body, the groups' actuators exist
// and are position servos, the box exists when a push_box key is set, no <contact><pair> would
// bypass the friction change.
void ValidatePlantSpec(const PlantSpec& spec, const mjModel* m);

// Throws PlantError naming "plant_randomization.<key>" when lo > hi or a bound is outside the
// key's allowed range (or a payload range is given without payload_body).
void ValidatePlantRandomization(const PlantRandomization& randomization);

// The plant of one episode: `base` with every randomized key drawn from `seed`. Each key draws
// from its own stream, random::DeriveSeed(random::DeriveSeed(seed, kPlantStream), key index), so
// adding a range to one key never changes another key's draw, and the draws are independent of the
// reset noise drawn from the same episode seed. Platform-identical (random::Rng).
inline constexpr uint64_t kPlantStream = 0x706c616e74ull;  // "plant"
PlantSpec Draw(const PlantRandomization& randomization, uint64_t seed, const PlantSpec& base = {});

// Validates against the model, then applies the spec to the sim's compiled model (nothing is
// changed when validation fails). Order: friction, mass_scale, payload, push box, servo gains,
// damping, armature, then mj_setConst when a mass, an inertia or an armature changed.
void ApplyPlant(const PlantSpec& spec, mjModel* m);

// The plant of a new episode: `sim` becomes a copy of `shipped` (the scene as loaded, kept aside by
// the sim) with `spec` applied, so that one episode's plant never carries into the next. `sim`
// keeps its address (mj_copyModel into it), so pointers to it stay valid. Both must be loads of
// the same scene; on any error `sim` is left as it was.
void ApplyPlantTo(const PlantSpec& spec, const mjModel* shipped, mjModel* sim);

// Every value of the spec, defaults included, for logs and summary.json.
nlohmann::json Describe(const PlantSpec& spec);
// The ranges, in the same layout ([lo, hi] or null per key), for the run's metadata.
nlohmann::json Describe(const PlantRandomization& randomization);

// The inverse of Describe, for flags and files that carry a spec as JSON: the keys Describe writes
// (null or absent: unchanged), `servo_gain_scale` also as one number (= {"all": x}). Throws
// PlantError naming "plant.<key>" for an unknown key, a wrong type or a bad value.
PlantSpec PlantSpecFromJson(const nlohmann::json& j);
// The same for ranges ([lo, hi] per key; payload {body, mass: [lo, hi], pos: [[lo, hi] x 3]}),
// naming "plant_randomization.<key>".
PlantRandomization PlantRandomizationFromJson(const nlohmann::json& j);

// A PlantError's what() for a spec read under another section: its leading "plant." key replaced
// by `section` + "." ("plant.friction: ..." as "planner_model.friction: ..." or, for a plant drawn
// from ranges, "plant_randomization.friction: ..."); any other message unchanged.
std::string InSection(const std::string& what, const std::string& section);

// The bodies this library calls the robot: the subtree of the root body that holds `root_body`
// ("pelvis" for the H1), i.e. every body whose body_rootid is that root's id. Throws PlantError if
// the body does not exist.
std::vector<int> RobotBodies(const mjModel* m, const std::string& root_body = "pelvis");

}  // namespace hbmpc::plant
