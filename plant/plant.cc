#include "plant/plant.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>
#include <utility>

#include "model/model.h"
#include "random/rng.h"

namespace hbmpc::plant {
namespace {

constexpr const char* kBoxBody = "box";

// The smallest value a key allows; `open` excludes it (a scale of 0 is meaningless, a mass of 0
// payload is nothing).
struct Bound {
  double lo;
  bool open;
};
constexpr Bound kPositive{0.0, true};
constexpr Bound kNonNegative{0.0, false};
constexpr Bound kFriction{mjMINMU, false};  // MuJoCo raises any smaller coefficient to mjMINMU

// The shortest text that reads back as the same double ("0.1", "1e-05").
std::string Num(double v) {
  for (int precision = 1; precision <= 17; ++precision) {
    std::ostringstream s;
    s.precision(precision);
    s << v;
    if (std::stod(s.str()) == v || !std::isfinite(v)) return s.str();
  }
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

std::string Allowed(Bound b) {
  std::string text(b.open ? "(" : "[");
  text += Num(b.lo);
  text += ", inf)";
  return text;
}

bool InBound(double v, Bound b) { return std::isfinite(v) && (b.open ? v > b.lo : v >= b.lo); }

void Check(const std::string& key, double v, Bound b, const char* what) {
  if (!InBound(v, b)) {
    throw PlantError(key + ": got " + Num(v) + "; allowed: " + Allowed(b) + " (" + what + ")");
  }
}

void CheckRange(const std::string& key, const Range& r, Bound b, const char* what) {
  if (!InBound(r.lo, b) || !InBound(r.hi, b)) {
    throw PlantError(key + ": got [" + Num(r.lo) + ", " + Num(r.hi) + "]; both bounds must be in " +
                     Allowed(b) + " (" + what + ")");
  }
  if (r.lo > r.hi) {
    throw PlantError(key + ": got [" + Num(r.lo) + ", " + Num(r.hi) + "]; lo must be <= hi");
  }
}

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const std::string& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

const std::map<std::string, std::vector<std::string>>& Groups() {
  static const auto* groups = [] {
    auto* g = new std::map<std::string, std::vector<std::string>>;
    std::vector<std::string> hips, knees, ankles, arms;
    for (const char* side : {"left", "right"}) {
      const std::string s(side);
      for (const char* j : {"_hip_yaw", "_hip_roll", "_hip_pitch"}) hips.push_back(s + j);
      knees.push_back(s + "_knee");
      ankles.push_back(s + "_ankle");
      for (const char* j : {"_shoulder_pitch", "_shoulder_roll", "_shoulder_yaw", "_elbow"}) {
        arms.push_back(s + j);
      }
    }
    std::vector<std::string> legs = hips;
    legs.insert(legs.end(), knees.begin(), knees.end());
    legs.insert(legs.end(), ankles.begin(), ankles.end());
    (*g)["hips"] = hips;
    (*g)["knees"] = knees;
    (*g)["ankles"] = ankles;
    (*g)["legs"] = legs;
    (*g)["torso"] = {"torso"};
    (*g)["arms"] = arms;
    (*g)["all"] = {};
    return g;
  }();
  return *groups;
}

void CheckGroupName(const std::string& key, const std::string& group) {
  if (Groups().count(group) == 0) {
    throw PlantError(key + ": unknown servo group '" + group +
                     "'; allowed: " + Join(ServoGroupNames()));
  }
}

// One actuator may be scaled by one group only, so that a scale means what it says.
void CheckGroupsDisjoint(const std::string& key, const std::vector<std::string>& groups) {
  if (std::find(groups.begin(), groups.end(), "all") != groups.end() && groups.size() > 1) {
    throw PlantError(key +
                     ": 'all' overlaps every other group; give either all or disjoint "
                     "groups (hips, knees, ankles, legs, torso, arms)");
  }
  std::map<std::string, std::string> owner;  // actuator name -> group
  for (const std::string& group : groups) {
    for (const std::string& a : Groups().at(group)) {
      auto [it, inserted] = owner.emplace(a, group);
      if (!inserted) {
        throw PlantError(key + ": groups '" + it->second + "' and '" + group +
                         "' both contain actuator '" + a + "'; give disjoint groups");
      }
    }
  }
}

// Actuator ids a group scales in this model; throws for names the model lacks.
std::vector<int> GroupActuatorIds(const mjModel* m, const std::string& group,
                                  const std::string& key) {
  std::vector<int> ids;
  if (group == "all") {
    for (int i = 0; i < m->nu; ++i) ids.push_back(i);
    return ids;
  }
  for (const std::string& name : ServoGroupActuators(group)) {
    const int id = mj_name2id(m, mjOBJ_ACTUATOR, name.c_str());
    if (id < 0) throw PlantError(key + ": the model has no actuator '" + name + "'");
    ids.push_back(id);
  }
  return ids;
}

bool IsPositionServo(const mjModel* m, int a) {
  const mjtNum* gain = m->actuator_gainprm + mjNGAIN * a;
  const mjtNum* bias = m->actuator_biasprm + mjNBIAS * a;
  return m->actuator_gaintype[a] == mjGAIN_FIXED && m->actuator_biastype[a] == mjBIAS_AFFINE &&
         bias[1] == -gain[0];
}

std::string ObjName(const mjModel* m, mjtObj type, int id) {
  const char* name = mj_id2name(m, type, id);
  if (name) return name;
  std::string unnamed("#");
  unnamed += std::to_string(id);  // GCC 12's -Wrestrict misfires on "#" + std::to_string(id)
  return unnamed;
}

int MaxPriority(const mjModel* m) {
  int p = 0;
  for (int g = 0; g < m->ngeom; ++g) p = std::max(p, m->geom_priority[g]);
  return p;
}

bool Colliding(const mjModel* m, int g) {
  return m->geom_contype[g] != 0 || m->geom_conaffinity[g] != 0;
}

std::vector<int> BodyGeoms(const mjModel* m, const std::vector<bool>& in_set) {
  std::vector<int> geoms;
  for (int g = 0; g < m->ngeom; ++g) {
    if (in_set[m->geom_bodyid[g]] && Colliding(m, g)) geoms.push_back(g);
  }
  return geoms;
}

std::vector<bool> Mask(const mjModel* m, const std::vector<int>& bodies) {
  std::vector<bool> mask(m->nbody, false);
  for (int b : bodies) mask[b] = true;
  return mask;
}

bool TouchesRobot(const PlantSpec& s) {
  return s.friction || s.payload || s.mass_scale != 1.0 || !s.servo_gain_scale.empty() ||
         s.joint_damping_scale != 1.0 || s.armature_scale != 1.0;
}

void CheckNoPairs(const mjModel* m, const std::vector<bool>& body_mask, const std::string& key) {
  for (int p = 0; p < m->npair; ++p) {
    for (int g : {m->pair_geom1[p], m->pair_geom2[p]}) {
      if (body_mask[m->geom_bodyid[g]]) {
        throw PlantError(key + ": geom '" + ObjName(m, mjOBJ_GEOM, g) +
                         "' is in an explicit <contact><pair>, whose friction the geom's does not "
                         "set; remove the pair or leave " +
                         key + " unset");
      }
    }
  }
}

// Point mass `mp` at `p` (body frame) merged into the body's inertial: mass, COM, and the inertia
// about the new COM by the parallel-axis theorem, re-diagonalised into body_inertia/body_iquat.
void AddPointMass(mjModel* m, int b, double mp, const std::array<double, 3>& p) {
  const double m0 = m->body_mass[b];
  const double total = m0 + mp;
  mjtNum* ipos = m->body_ipos + 3 * b;
  mjtNum c[3];
  for (int i = 0; i < 3; ++i) c[i] = (m0 * ipos[i] + mp * p[i]) / total;
  mjtNum rot[9];
  mju_quat2Mat(rot, m->body_iquat + 4 * b);
  const mjtNum* diag = m->body_inertia + 3 * b;
  mjtNum inertia[9];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      double sum = 0;
      for (int k = 0; k < 3; ++k) sum += rot[3 * i + k] * diag[k] * rot[3 * j + k];
      inertia[3 * i + j] = sum;
    }
  }
  mjtNum d0[3], dp[3];
  for (int i = 0; i < 3; ++i) {
    d0[i] = ipos[i] - c[i];
    dp[i] = p[i] - c[i];
  }
  const double d0sq = d0[0] * d0[0] + d0[1] * d0[1] + d0[2] * d0[2];
  const double dpsq = dp[0] * dp[0] + dp[1] * dp[1] + dp[2] * dp[2];
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      const double delta = i == j ? 1.0 : 0.0;
      inertia[3 * i + j] +=
          m0 * (d0sq * delta - d0[i] * d0[j]) + mp * (dpsq * delta - dp[i] * dp[j]);
    }
  }
  mjtNum eigval[3], eigvec[9], quat[4];
  mju_eig3(eigval, eigvec, quat, inertia);
  m->body_mass[b] = total;
  for (int i = 0; i < 3; ++i) {
    ipos[i] = c[i];
    m->body_inertia[3 * b + i] = eigval[i];
  }
  for (int i = 0; i < 4; ++i) m->body_iquat[4 * b + i] = quat[i];
}

nlohmann::json RangeJson(const Range& r) { return nlohmann::json::array({r.lo, r.hi}); }

template <class T>
nlohmann::json OrNull(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

nlohmann::json OrNullRange(const std::optional<Range>& r) {
  return r ? RangeJson(*r) : nlohmann::json(nullptr);
}

// JSON readers: every error names the key and what was expected.
void OnlyKeys(const nlohmann::json& j, const std::string& key,
              const std::vector<std::string>& allowed) {
  if (!j.is_object()) throw PlantError(key + ": expected an object, got " + j.dump());
  for (const auto& [name, value] : j.items()) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      throw PlantError(key + "." + name + ": unknown key; allowed: " + Join(allowed));
    }
  }
}

bool Present(const nlohmann::json& j, const char* name) {
  return j.contains(name) && !j.at(name).is_null();
}

double NumberAt(const nlohmann::json& j, const std::string& key) {
  if (!j.is_number()) throw PlantError(key + ": expected a number, got " + j.dump());
  return j.get<double>();
}

Range RangeAt(const nlohmann::json& j, const std::string& key) {
  if (!j.is_array() || j.size() != 2 || !j[0].is_number() || !j[1].is_number()) {
    throw PlantError(key + ": expected [lo, hi], got " + j.dump());
  }
  return {j[0].get<double>(), j[1].get<double>()};
}

std::string StringAt(const nlohmann::json& j, const std::string& key) {
  if (!j.is_string()) throw PlantError(key + ": expected a name, got " + j.dump());
  return j.get<std::string>();
}

}  // namespace

const std::vector<std::string>& ServoGroupNames() {
  static const std::vector<std::string> names = {"all",    "legs",  "hips", "knees",
                                                 "ankles", "torso", "arms"};
  return names;
}

const std::vector<std::string>& ServoGroupActuators(const std::string& group) {
  CheckGroupName("plant.servo_gain_scale", group);
  return Groups().at(group);
}

bool PlantSpec::IsDefault() const {
  return !friction && !payload && mass_scale == 1.0 && servo_gain_scale.empty() &&
         joint_damping_scale == 1.0 && armature_scale == 1.0 && !push_box_mass &&
         !push_box_friction;
}

bool PlantRandomization::IsEmpty() const {
  return !friction && !payload_body && !payload_mass && !payload_pos && !mass_scale &&
         servo_gain_scale.empty() && !joint_damping_scale && !armature_scale && !push_box_mass &&
         !push_box_friction;
}

std::string InSection(const std::string& what, const std::string& section) {
  return what.rfind("plant.", 0) == 0 ? section + what.substr(5) : what;
}

std::vector<int> RobotBodies(const mjModel* m, const std::string& root_body) {
  const int id = mj_name2id(m, mjOBJ_BODY, root_body.c_str());
  if (id <= 0) {
    throw PlantError("plant: the model has no body '" + root_body +
                     "' (the robot's root); the plant keys need the H1's scenes");
  }
  const int root = m->body_rootid[id];
  std::vector<int> bodies;
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] == root) bodies.push_back(b);
  }
  return bodies;
}

void ValidatePlantSpec(const PlantSpec& s) {
  if (s.friction) {
    Check("plant.friction", *s.friction, kFriction, "sliding friction coefficient");
  }
  if (s.payload) {
    if (s.payload->body.empty()) {
      throw PlantError("plant.payload.body: missing; name a robot body, e.g. torso_link");
    }
    Check("plant.payload.mass", s.payload->mass, kNonNegative, "kg");
    for (int i = 0; i < 3; ++i) {
      if (!std::isfinite(s.payload->pos[i])) {
        throw PlantError(
            "plant.payload.pos: got a non-finite coordinate; allowed: finite metres "
            "in the body frame");
      }
    }
  }
  Check("plant.mass_scale", s.mass_scale, kPositive, "factor on every robot body's mass");
  std::vector<std::string> groups;
  for (const auto& [group, scale] : s.servo_gain_scale) {
    CheckGroupName("plant.servo_gain_scale", group);
    Check("plant.servo_gain_scale." + group, scale, kPositive, "factor on the servos' kp and kv");
    groups.push_back(group);
  }
  CheckGroupsDisjoint("plant.servo_gain_scale", groups);
  Check("plant.joint_damping_scale", s.joint_damping_scale, kPositive,
        "factor on the robot's joint damping");
  Check("plant.armature_scale", s.armature_scale, kPositive, "factor on the robot's armature");
  if (s.push_box_mass) Check("plant.push_box_mass", *s.push_box_mass, kPositive, "kg");
  if (s.push_box_friction) {
    Check("plant.push_box_friction", *s.push_box_friction, kFriction,
          "sliding friction coefficient");
  }
}

void ValidatePlantSpec(const PlantSpec& s, const mjModel* m) {
  ValidatePlantSpec(s);
  if (TouchesRobot(s)) {
    const std::vector<int> robot = RobotBodies(m);
    const std::vector<bool> mask = Mask(m, robot);
    if (s.payload) {
      const int b = mj_name2id(m, mjOBJ_BODY, s.payload->body.c_str());
      if (b < 0 || !mask[b]) {
        std::vector<std::string> names;
        for (int r : robot) names.push_back(ObjName(m, mjOBJ_BODY, r));
        throw PlantError("plant.payload.body: '" + s.payload->body +
                         "' is not a body of the robot; allowed: " + Join(names));
      }
    }
    for (const auto& [group, scale] : s.servo_gain_scale) {
      const std::string key = "plant.servo_gain_scale." + group;
      for (int a : GroupActuatorIds(m, group, key)) {
        if (!IsPositionServo(m, a)) {
          throw PlantError(key + ": actuator '" + ObjName(m, mjOBJ_ACTUATOR, a) +
                           "' is not a position servo (gaintype fixed, biastype affine, "
                           "biasprm[1] = -gainprm[0]); only servos can be scaled");
        }
      }
    }
    if (s.friction) CheckNoPairs(m, mask, "plant.friction");
  }
  if (s.push_box_mass || s.push_box_friction) {
    const int box = mj_name2id(m, mjOBJ_BODY, kBoxBody);
    const std::string key = s.push_box_mass ? "plant.push_box_mass" : "plant.push_box_friction";
    if (box < 0) {
      throw PlantError(key + ": the scene has no body 'box' (only the push scene has one)");
    }
    if (s.push_box_mass && m->body_mass[box] <= 0) {
      throw PlantError("plant.push_box_mass: the scene's box has no mass to scale its inertia by");
    }
    if (s.push_box_friction) {
      std::vector<bool> mask(m->nbody, false);
      mask[box] = true;
      CheckNoPairs(m, mask, "plant.push_box_friction");
    }
  }
}

void ValidatePlantRandomization(const PlantRandomization& r) {
  const std::string p = "plant_randomization.";
  if (r.friction) CheckRange(p + "friction", *r.friction, kFriction, "sliding friction");
  if ((r.payload_mass || r.payload_pos) && !r.payload_body) {
    throw PlantError(p + "payload.body: missing; a payload range needs the body it sits on");
  }
  if (r.payload_body && !r.payload_mass) {
    throw PlantError(p + "payload.mass: missing; give the payload's mass range in kg");
  }
  if (r.payload_body && r.payload_body->empty()) {
    throw PlantError(p + "payload.body: empty; name a robot body, e.g. torso_link");
  }
  if (r.payload_mass) CheckRange(p + "payload.mass", *r.payload_mass, kNonNegative, "kg");
  if (r.payload_pos) {
    for (int i = 0; i < 3; ++i) {
      const Range& axis = (*r.payload_pos)[i];
      const std::string key = p + "payload.pos[" + std::to_string(i) + "]";
      if (!std::isfinite(axis.lo) || !std::isfinite(axis.hi)) {
        throw PlantError(key + ": got a non-finite bound; allowed: finite metres");
      }
      if (axis.lo > axis.hi) {
        throw PlantError(key + ": got [" + Num(axis.lo) + ", " + Num(axis.hi) +
                         "]; lo must be <= hi");
      }
    }
  }
  if (r.mass_scale) CheckRange(p + "mass_scale", *r.mass_scale, kPositive, "factor");
  for (const auto& [group, range] : r.servo_gain_scale) {
    CheckGroupName(p + "servo_gain_scale", group);
    CheckRange(p + "servo_gain_scale." + group, range, kPositive, "factor");
  }
  std::vector<std::string> groups;
  for (const auto& [group, range] : r.servo_gain_scale) groups.push_back(group);
  CheckGroupsDisjoint(p + "servo_gain_scale", groups);
  if (r.joint_damping_scale) {
    CheckRange(p + "joint_damping_scale", *r.joint_damping_scale, kPositive, "factor");
  }
  if (r.armature_scale) CheckRange(p + "armature_scale", *r.armature_scale, kPositive, "factor");
  if (r.push_box_mass) CheckRange(p + "push_box_mass", *r.push_box_mass, kPositive, "kg");
  if (r.push_box_friction) {
    CheckRange(p + "push_box_friction", *r.push_box_friction, kFriction, "sliding friction");
  }
}

PlantSpec Draw(const PlantRandomization& r, uint64_t seed, const PlantSpec& base) {
  ValidatePlantRandomization(r);
  const uint64_t plant_seed = random::DeriveSeed(seed, kPlantStream);
  // Stream numbers are part of the documented draw: never renumber an existing key.
  auto draw = [plant_seed](uint64_t stream, const Range& range) {
    random::Rng rng(random::DeriveSeed(plant_seed, stream));
    return range.lo == range.hi ? range.lo : rng.Uniform(range.lo, range.hi);
  };
  PlantSpec s = base;
  if (r.friction) s.friction = draw(0, *r.friction);
  if (r.payload_body) {
    Payload payload;
    payload.body = *r.payload_body;
    if (base.payload && base.payload->body == payload.body) payload.pos = base.payload->pos;
    payload.mass = draw(1, *r.payload_mass);
    if (r.payload_pos) {
      for (int i = 0; i < 3; ++i) payload.pos[i] = draw(20 + i, (*r.payload_pos)[i]);
    }
    s.payload = payload;
  }
  if (r.mass_scale) s.mass_scale = draw(3, *r.mass_scale);
  const std::vector<std::string>& names = ServoGroupNames();
  for (const auto& [group, range] : r.servo_gain_scale) {
    const auto index = std::find(names.begin(), names.end(), group) - names.begin();
    s.servo_gain_scale[group] = draw(100 + static_cast<uint64_t>(index), range);
  }
  if (r.joint_damping_scale) s.joint_damping_scale = draw(5, *r.joint_damping_scale);
  if (r.armature_scale) s.armature_scale = draw(6, *r.armature_scale);
  if (r.push_box_mass) s.push_box_mass = draw(7, *r.push_box_mass);
  if (r.push_box_friction) s.push_box_friction = draw(8, *r.push_box_friction);
  ValidatePlantSpec(s);
  return s;
}

void ApplyPlant(const PlantSpec& s, mjModel* m) {
  ValidatePlantSpec(s, m);
  if (s.IsDefault()) return;
  bool constants_changed = false;
  const int top_priority = MaxPriority(m);
  std::vector<int> robot;
  std::vector<bool> robot_mask;
  if (TouchesRobot(s)) {
    robot = RobotBodies(m);
    robot_mask = Mask(m, robot);
  }

  if (s.friction) {
    // A higher priority makes MuJoCo take this geom's parameters whole instead of the max of the
    // two; the robot ranks above the box so that `friction` decides robot-box contacts too.
    for (int g : BodyGeoms(m, robot_mask)) {
      m->geom_friction[3 * g] = *s.friction;
      m->geom_priority[g] = top_priority + 2;
    }
  }
  if (s.mass_scale != 1.0) {
    for (int b : robot) {
      m->body_mass[b] *= s.mass_scale;
      for (int i = 0; i < 3; ++i) m->body_inertia[3 * b + i] *= s.mass_scale;
    }
    constants_changed = true;
  }
  if (s.payload && s.payload->mass > 0) {
    AddPointMass(m, mj_name2id(m, mjOBJ_BODY, s.payload->body.c_str()), s.payload->mass,
                 s.payload->pos);
    constants_changed = true;
  }
  if (s.push_box_mass || s.push_box_friction) {
    const int box = mj_name2id(m, mjOBJ_BODY, kBoxBody);
    if (s.push_box_mass) {
      // Same shape and uniform density: the inertia scales with the mass.
      const double ratio = *s.push_box_mass / m->body_mass[box];
      m->body_mass[box] = *s.push_box_mass;
      for (int i = 0; i < 3; ++i) m->body_inertia[3 * box + i] *= ratio;
      constants_changed = true;
    }
    if (s.push_box_friction) {
      std::vector<bool> mask(m->nbody, false);
      mask[box] = true;
      for (int g : BodyGeoms(m, mask)) {
        m->geom_friction[3 * g] = *s.push_box_friction;
        m->geom_priority[g] = top_priority + 1;
      }
    }
  }
  for (const auto& [group, scale] : s.servo_gain_scale) {
    for (int a : GroupActuatorIds(m, group, "plant.servo_gain_scale." + group)) {
      m->actuator_gainprm[mjNGAIN * a] *= scale;
      m->actuator_biasprm[mjNBIAS * a + 1] *= scale;
      m->actuator_biasprm[mjNBIAS * a + 2] *= scale;
    }
  }
  if (s.joint_damping_scale != 1.0 || s.armature_scale != 1.0) {
    for (int dof = 0; dof < m->nv; ++dof) {
      if (!robot_mask[m->dof_bodyid[dof]]) continue;
      m->dof_damping[dof] *= s.joint_damping_scale;
      m->dof_armature[dof] *= s.armature_scale;
    }
    if (s.armature_scale != 1.0) constants_changed = true;
  }
  if (constants_changed) {
    // Subtree masses, invweights (the contact softness) and actuator_acc0 follow the new inertia,
    // as a compile of the changed MJCF would give.
    model::DataPtr scratch = model::MakeData(m);
    mj_setConst(m, scratch.get());
  }
}

void ApplyPlantTo(const PlantSpec& s, const mjModel* shipped, mjModel* sim) {
  // mj_copyModel into an existing model aborts the process (mju_error) on other sizes.
  if (shipped->nbuffer != sim->nbuffer || shipped->nbody != sim->nbody ||
      shipped->ngeom != sim->ngeom || shipped->nu != sim->nu || shipped->nv != sim->nv) {
    throw PlantError("plant: the sim's model and the shipped one are not loads of the same scene");
  }
  ValidatePlantSpec(s, shipped);
  mj_copyModel(sim, shipped);
  ApplyPlant(s, sim);
}

PlantSpec PlantSpecFromJson(const nlohmann::json& j) {
  const std::string p = "plant";
  OnlyKeys(j, p,
           {"friction", "payload", "mass_scale", "servo_gain_scale", "joint_damping_scale",
            "armature_scale", "push_box_mass", "push_box_friction"});
  PlantSpec s;
  if (Present(j, "friction")) s.friction = NumberAt(j["friction"], p + ".friction");
  if (Present(j, "payload")) {
    const nlohmann::json& payload = j["payload"];
    OnlyKeys(payload, p + ".payload", {"body", "mass", "pos"});
    for (const char* required : {"body", "mass"}) {
      if (!Present(payload, required)) {
        throw PlantError(p + ".payload." + required + ": missing");
      }
    }
    Payload value;
    value.body = StringAt(payload["body"], p + ".payload.body");
    value.mass = NumberAt(payload["mass"], p + ".payload.mass");
    if (Present(payload, "pos")) {
      const nlohmann::json& pos = payload["pos"];
      if (!pos.is_array() || pos.size() != 3) {
        throw PlantError(p + ".payload.pos: expected [x, y, z] (m), got " + pos.dump());
      }
      for (int i = 0; i < 3; ++i) value.pos[i] = NumberAt(pos[i], p + ".payload.pos");
    }
    s.payload = value;
  }
  if (Present(j, "mass_scale")) s.mass_scale = NumberAt(j["mass_scale"], p + ".mass_scale");
  if (Present(j, "servo_gain_scale")) {
    const nlohmann::json& gains = j["servo_gain_scale"];
    if (gains.is_number()) {
      s.servo_gain_scale["all"] = gains.get<double>();
    } else {
      OnlyKeys(gains, p + ".servo_gain_scale", ServoGroupNames());
      for (const auto& [group, value] : gains.items()) {
        s.servo_gain_scale[group] = NumberAt(value, p + ".servo_gain_scale." + group);
      }
    }
  }
  if (Present(j, "joint_damping_scale")) {
    s.joint_damping_scale = NumberAt(j["joint_damping_scale"], p + ".joint_damping_scale");
  }
  if (Present(j, "armature_scale")) {
    s.armature_scale = NumberAt(j["armature_scale"], p + ".armature_scale");
  }
  if (Present(j, "push_box_mass")) {
    s.push_box_mass = NumberAt(j["push_box_mass"], p + ".push_box_mass");
  }
  if (Present(j, "push_box_friction")) {
    s.push_box_friction = NumberAt(j["push_box_friction"], p + ".push_box_friction");
  }
  ValidatePlantSpec(s);
  return s;
}

PlantRandomization PlantRandomizationFromJson(const nlohmann::json& j) {
  const std::string p = "plant_randomization";
  OnlyKeys(j, p,
           {"friction", "payload", "mass_scale", "servo_gain_scale", "joint_damping_scale",
            "armature_scale", "push_box_mass", "push_box_friction"});
  PlantRandomization r;
  auto range = [&](const char* name, std::optional<Range>& out) {
    if (Present(j, name)) out = RangeAt(j[name], p + "." + name);
  };
  range("friction", r.friction);
  range("mass_scale", r.mass_scale);
  range("joint_damping_scale", r.joint_damping_scale);
  range("armature_scale", r.armature_scale);
  range("push_box_mass", r.push_box_mass);
  range("push_box_friction", r.push_box_friction);
  if (Present(j, "payload")) {
    const nlohmann::json& payload = j["payload"];
    OnlyKeys(payload, p + ".payload", {"body", "mass", "pos"});
    if (Present(payload, "body")) r.payload_body = StringAt(payload["body"], p + ".payload.body");
    if (Present(payload, "mass")) r.payload_mass = RangeAt(payload["mass"], p + ".payload.mass");
    if (Present(payload, "pos")) {
      const nlohmann::json& pos = payload["pos"];
      if (!pos.is_array() || pos.size() != 3) {
        throw PlantError(p + ".payload.pos: expected [[lo, hi], [lo, hi], [lo, hi]] (m), got " +
                         pos.dump());
      }
      std::array<Range, 3> axes;
      for (int i = 0; i < 3; ++i) {
        axes[i] = RangeAt(pos[i], p + ".payload.pos[" + std::to_string(i) + "]");
      }
      r.payload_pos = axes;
    }
  }
  if (Present(j, "servo_gain_scale")) {
    const nlohmann::json& gains = j["servo_gain_scale"];
    if (gains.is_array()) {
      r.servo_gain_scale["all"] = RangeAt(gains, p + ".servo_gain_scale");
    } else {
      OnlyKeys(gains, p + ".servo_gain_scale", ServoGroupNames());
      for (const auto& [group, value] : gains.items()) {
        r.servo_gain_scale[group] = RangeAt(value, p + ".servo_gain_scale." + group);
      }
    }
  }
  ValidatePlantRandomization(r);
  return r;
}

nlohmann::json Describe(const PlantSpec& s) {
  nlohmann::json j;
  j["friction"] = OrNull(s.friction);
  if (s.payload) {
    j["payload"] = {{"body", s.payload->body},
                    {"mass", s.payload->mass},
                    {"pos", {s.payload->pos[0], s.payload->pos[1], s.payload->pos[2]}}};
  } else {
    j["payload"] = nullptr;
  }
  j["mass_scale"] = s.mass_scale;
  j["servo_gain_scale"] = nlohmann::json::object();
  for (const auto& [group, scale] : s.servo_gain_scale) j["servo_gain_scale"][group] = scale;
  j["joint_damping_scale"] = s.joint_damping_scale;
  j["armature_scale"] = s.armature_scale;
  j["push_box_mass"] = OrNull(s.push_box_mass);
  j["push_box_friction"] = OrNull(s.push_box_friction);
  return j;
}

nlohmann::json Describe(const PlantRandomization& r) {
  nlohmann::json j;
  j["friction"] = OrNullRange(r.friction);
  if (r.payload_body) {
    nlohmann::json payload = {{"body", *r.payload_body}, {"mass", OrNullRange(r.payload_mass)}};
    if (r.payload_pos) {
      payload["pos"] = {RangeJson((*r.payload_pos)[0]), RangeJson((*r.payload_pos)[1]),
                        RangeJson((*r.payload_pos)[2])};
    } else {
      payload["pos"] = nullptr;
    }
    j["payload"] = payload;
  } else {
    j["payload"] = nullptr;
  }
  j["mass_scale"] = OrNullRange(r.mass_scale);
  j["servo_gain_scale"] = nlohmann::json::object();
  for (const auto& [group, range] : r.servo_gain_scale) {
    j["servo_gain_scale"][group] = RangeJson(range);
  }
  j["joint_damping_scale"] = OrNullRange(r.joint_damping_scale);
  j["armature_scale"] = OrNullRange(r.armature_scale);
  j["push_box_mass"] = OrNullRange(r.push_box_mass);
  j["push_box_friction"] = OrNullRange(r.push_box_friction);
  return j;
}

}  // namespace hbmpc::plant
