#pragma once
// DisturbanceSpec to and from JSON in the scenario's layout, for flags, logs and summary.json:
//   {"pushes": [{"at": 6, "body": "pelvis", "force": [0, 150, 0], "duration": 0.1}],
//    "random_pushes": {"every": [4, 8], "impulse": 20, "duration": 0.1, "body": "pelvis",
//                      "start": 0},
//    "velocity_kicks": {"every": [15, 15], "max_dv_xy": 1, "max_dv_z": 0, "body": "pelvis",
//                       "start": 0}}
// Absent or null keys take the defaults of schedule.h (no disturbance, body pelvis, start 0).

#include <nlohmann/json.hpp>

#include "disturbances/schedule.h"

namespace hbmpc::disturbances {

// Every value, defaults included (null for an absent stream).
nlohmann::json Describe(const DisturbanceSpec& spec);

// Throws DisturbanceError naming the key ("random_pushes.every", "pushes[0].force") for an unknown
// key, a wrong type or a bad value (Validate without a model).
DisturbanceSpec DisturbanceSpecFromJson(const nlohmann::json& j);

}  // namespace hbmpc::disturbances
