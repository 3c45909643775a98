#pragma once
// The H1 facts the asset tests check against (the robot's published kinematics, inertia, joints and
// actuators), kept here so that a clone holds everything the tests need. Changing a number here
// needs a source for it.

#include <array>
#include <string_view>

namespace hbmpc::assets {

struct BodyFact {
  std::string_view name;
  std::string_view parent;
  std::array<double, 3> pos;  // in the parent frame
  std::array<double, 4> quat;
  double mass;
  std::array<double, 3> inertial_pos;  // in the body frame
  std::array<double, 4> inertial_quat;
  std::array<double, 3> diaginertia;
};

// Every robot body but the two empty hand bodies, which the project's model leaves out. The pelvis
// pos is not a fact (its free joint sets it) and is not checked.
inline constexpr std::array<BodyFact, 20> kBodies{{
    {"pelvis",
     "world",
     {0, 0, 2.7},
     {1, 0, 0, 0},
     5.39,
     {-0.0002, 4e-05, -0.04522},
     {0.498303, 0.499454, -0.500496, 0.501741},
     {0.0490211, 0.0445821, 0.00824619}},
    {"left_hip_yaw_link",
     "pelvis",
     {0, 0.0875, -0.1742},
     {1, 0, 0, 0},
     2.244,
     {-0.04923, 0.0001, 0.0072},
     {0.69699, 0.219193, 0.233287, 0.641667},
     {0.00304494, 0.00296885, 0.00189201}},
    {"left_hip_roll_link",
     "left_hip_yaw_link",
     {0.039468, 0, 0},
     {1, 0, 0, 0},
     2.232,
     {-0.0058, -0.00319, -9e-05},
     {0.0438242, 0.70721, -0.0729075, 0.701867},
     {0.00243264, 0.00225325, 0.00205492}},
    {"left_hip_pitch_link",
     "left_hip_roll_link",
     {0, 0.11536, 0},
     {1, 0, 0, 0},
     4.152,
     {0.00746, -0.02346, -0.08193},
     {0.979828, 0.0513522, -0.0169854, -0.192382},
     {0.0829503, 0.0821457, 0.00510909}},
    {"left_knee_link",
     "left_hip_pitch_link",
     {0, 0, -0.4},
     {1, 0, 0, 0},
     1.721,
     {-0.00136, -0.00512, -0.1384},
     {0.626132, -0.034227, -0.0416277, 0.777852},
     {0.0125237, 0.0123104, 0.0019428}},
    {"left_ankle_link",
     "left_knee_link",
     {0, 0, -0.4},
     {1, 0, 0, 0},
     0.552448,
     {0.048568, 0, -0.045609},
     {0.489385, 0.510394, 0.510394, 0.489385},
     {0.00362, 0.00355701, 0.000149987}},
    {"right_hip_yaw_link",
     "pelvis",
     {0, -0.0875, -0.1742},
     {1, 0, 0, 0},
     2.244,
     {-0.04923, -0.0001, 0.0072},
     {0.641667, 0.233287, 0.219193, 0.69699},
     {0.00304494, 0.00296885, 0.00189201}},
    {"right_hip_roll_link",
     "right_hip_yaw_link",
     {0.039468, 0, 0},
     {1, 0, 0, 0},
     2.232,
     {-0.0058, 0.00319, -9e-05},
     {-0.0438242, 0.70721, 0.0729075, 0.701867},
     {0.00243264, 0.00225325, 0.00205492}},
    {"right_hip_pitch_link",
     "right_hip_roll_link",
     {0, -0.11536, 0},
     {1, 0, 0, 0},
     4.152,
     {0.00746, 0.02346, -0.08193},
     {0.979828, -0.0513522, -0.0169854, 0.192382},
     {0.0829503, 0.0821457, 0.00510909}},
    {"right_knee_link",
     "right_hip_pitch_link",
     {0, 0, -0.4},
     {1, 0, 0, 0},
     1.721,
     {-0.00136, 0.00512, -0.1384},
     {0.777852, -0.0416277, -0.034227, 0.626132},
     {0.0125237, 0.0123104, 0.0019428}},
    {"right_ankle_link",
     "right_knee_link",
     {0, 0, -0.4},
     {1, 0, 0, 0},
     0.552448,
     {0.048568, 0, -0.045609},
     {0.489385, 0.510394, 0.510394, 0.489385},
     {0.00362, 0.00355701, 0.000149987}},
    {"torso_link",
     "pelvis",
     {0, 0, 0},
     {1, 0, 0, 0},
     17.789,
     {0.000489, 0.002797, 0.20484},
     {0.999989, -0.00130808, -0.00282289, -0.00349105},
     {0.487315, 0.409628, 0.127837}},
    {"left_shoulder_pitch_link",
     "torso_link",
     {0.0055, 0.15535, 0.42999},
     {0.976296, 0.216438, 0, 0},
     1.033,
     {0.005045, 0.053657, -0.015715},
     {0.814858, 0.579236, -0.0201072, -0.00936488},
     {0.00129936, 0.000987113, 0.000858198}},
    {"left_shoulder_roll_link",
     "left_shoulder_pitch_link",
     {-0.0055, 0.0565, -0.0165},
     {0.976296, -0.216438, 0, 0},
     0.793,
     {0.000679, 0.00115, -0.094076},
     {0.732491, 0.00917179, 0.0766656, 0.676384},
     {0.00170388, 0.00158256, 0.00100336}},
    {"left_shoulder_yaw_link",
     "left_shoulder_roll_link",
     {0, 0, -0.1343},
     {1, 0, 0, 0},
     0.839,
     {0.01365, 0.002767, -0.16266},
     {0.703042, -0.0331229, -0.0473362, 0.708798},
     {0.00408038, 0.00370367, 0.000622687}},
    {"left_elbow_link",
     "left_shoulder_yaw_link",
     {0.0185, 0, -0.198},
     {1, 0, 0, 0},
     0.669,
     {0.15908, -0.000144, -0.015776},
     {0.0765232, 0.720327, 0.0853116, 0.684102},
     {0.00601829, 0.00600579, 0.000408305}},
    {"right_shoulder_pitch_link",
     "torso_link",
     {0.0055, -0.15535, 0.42999},
     {0.976296, -0.216438, 0, 0},
     1.033,
     {0.005045, -0.053657, -0.015715},
     {0.579236, 0.814858, 0.00936488, 0.0201072},
     {0.00129936, 0.000987113, 0.000858198}},
    {"right_shoulder_roll_link",
     "right_shoulder_pitch_link",
     {-0.0055, -0.0565, -0.0165},
     {0.976296, 0.216438, 0, 0},
     0.793,
     {0.000679, -0.00115, -0.094076},
     {0.676384, 0.0766656, 0.00917179, 0.732491},
     {0.00170388, 0.00158256, 0.00100336}},
    {"right_shoulder_yaw_link",
     "right_shoulder_roll_link",
     {0, 0, -0.1343},
     {1, 0, 0, 0},
     0.839,
     {0.01365, -0.002767, -0.16266},
     {0.708798, -0.0473362, -0.0331229, 0.703042},
     {0.00408038, 0.00370367, 0.000622687}},
    {"right_elbow_link",
     "right_shoulder_yaw_link",
     {0.0185, 0, -0.198},
     {1, 0, 0, 0},
     0.669,
     {0.15908, 0.000144, -0.015776},
     {-0.0765232, 0.720327, -0.0853116, 0.684102},
     {0.00601829, 0.00600579, 0.000408305}},
}};

struct JointFact {
  std::string_view name;
  std::string_view body;
  std::array<double, 3> axis;
  std::array<double, 2> range;
};

// The 19 hinges in qpos order (which is also the actuator order).
inline constexpr std::array<JointFact, 19> kHinges{{
    {"left_hip_yaw", "left_hip_yaw_link", {0, 0, 1}, {-0.43, 0.43}},
    {"left_hip_roll", "left_hip_roll_link", {1, 0, 0}, {-0.43, 0.43}},
    {"left_hip_pitch", "left_hip_pitch_link", {0, 1, 0}, {-3.14, 2.53}},
    {"left_knee", "left_knee_link", {0, 1, 0}, {-0.26, 2.05}},
    {"left_ankle", "left_ankle_link", {0, 1, 0}, {-0.87, 0.52}},
    {"right_hip_yaw", "right_hip_yaw_link", {0, 0, 1}, {-0.43, 0.43}},
    {"right_hip_roll", "right_hip_roll_link", {1, 0, 0}, {-0.43, 0.43}},
    {"right_hip_pitch", "right_hip_pitch_link", {0, 1, 0}, {-3.14, 2.53}},
    {"right_knee", "right_knee_link", {0, 1, 0}, {-0.26, 2.05}},
    {"right_ankle", "right_ankle_link", {0, 1, 0}, {-0.87, 0.52}},
    {"torso", "torso_link", {0, 0, 1}, {-2.35, 2.35}},
    {"left_shoulder_pitch", "left_shoulder_pitch_link", {0, 1, 0}, {-2.87, 2.87}},
    {"left_shoulder_roll", "left_shoulder_roll_link", {1, 0, 0}, {-0.34, 3.11}},
    {"left_shoulder_yaw", "left_shoulder_yaw_link", {0, 0, 1}, {-1.3, 4.45}},
    {"left_elbow", "left_elbow_link", {0, 1, 0}, {-1.25, 2.61}},
    {"right_shoulder_pitch", "right_shoulder_pitch_link", {0, 1, 0}, {-2.87, 2.87}},
    {"right_shoulder_roll", "right_shoulder_roll_link", {1, 0, 0}, {-3.11, 0.34}},
    {"right_shoulder_yaw", "right_shoulder_yaw_link", {0, 0, 1}, {-4.45, 1.3}},
    {"right_elbow", "right_elbow_link", {0, 1, 0}, {-1.25, 2.61}},
}};

inline constexpr double kJointDamping = 1.0;
inline constexpr double kJointArmature = 0.1;

struct ActuatorFact {
  std::string_view name;  // also the name of the joint it drives
  double kp;
  double kv;
  std::array<double, 2> ctrlrange;
  std::array<double, 2> forcerange;
};

// HumanoidBench actuator order.
inline constexpr std::array<ActuatorFact, 19> kActuators{{
    {"left_hip_yaw", 200, 5, {-0.43, 0.43}, {-200, 200}},
    {"left_hip_roll", 200, 5, {-0.43, 0.43}, {-200, 200}},
    {"left_hip_pitch", 200, 5, {-3.14, 2.53}, {-200, 200}},
    {"left_knee", 300, 6, {-0.26, 2.05}, {-300, 300}},
    {"left_ankle", 40, 2, {-0.87, 0.52}, {-40, 40}},
    {"right_hip_yaw", 200, 5, {-0.43, 0.43}, {-200, 200}},
    {"right_hip_roll", 200, 5, {-0.43, 0.43}, {-200, 200}},
    {"right_hip_pitch", 200, 5, {-3.14, 2.53}, {-200, 200}},
    {"right_knee", 300, 6, {-0.26, 2.05}, {-300, 300}},
    {"right_ankle", 40, 2, {-0.87, 0.52}, {-40, 40}},
    {"torso", 300, 6, {-2.35, 2.35}, {-200, 200}},
    {"left_shoulder_pitch", 100, 2, {-2.87, 2.87}, {-40, 40}},
    {"left_shoulder_roll", 100, 2, {-0.34, 3.11}, {-40, 40}},
    {"left_shoulder_yaw", 100, 2, {-1.3, 4.45}, {-18, 18}},
    {"left_elbow", 100, 2, {-1.25, 2.61}, {-18, 18}},
    {"right_shoulder_pitch", 100, 2, {-2.87, 2.87}, {-40, 40}},
    {"right_shoulder_roll", 100, 2, {-3.11, 0.34}, {-40, 40}},
    {"right_shoulder_yaw", 100, 2, {-4.45, 1.3}, {-18, 18}},
    {"right_elbow", 100, 2, {-1.25, 2.61}, {-18, 18}},
}};

inline constexpr double kRobotMass = 51.6499;  // kg, the sum of kBodies' masses

// Keyframe home: free joint (x y z qw qx qy qz), then the hinges in kHinges order.
inline constexpr std::array<double, 26> kHomeQpos{0,    0,   0.98, 1, 0, 0,    0,   0,    0,
                                                  -0.4, 0.8, -0.4, 0, 0, -0.4, 0.8, -0.4, 0,
                                                  0,    0,   0,    0, 0, 0,    0,   0};

}  // namespace hbmpc::assets
