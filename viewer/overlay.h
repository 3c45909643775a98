#pragma once
// The text over the scene — task, method, time, score, real-time factor, planner time — from the
// latest messages, the same for a live bus and a log.

#include <cstdint>
#include <string>

#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "viewer/scene_renderer.h"

namespace hbmpc::viewer {

struct OverlayFacts {
  const hbmpc_msgs::robot_state_t* state = nullptr;              // required
  const hbmpc_msgs::episode_status_t* status = nullptr;          // none yet: task unknown
  const hbmpc_msgs::planner_status_t* planner_status = nullptr;  // none: planner ms unknown
  double realtime_factor = -1;  // sim seconds per wall second; negative when unknown
  // The plan's own planner name: the method line falls back to it when the status names none.
  std::string plan_planner;
};

Overlay MakeOverlay(const OverlayFacts& facts);

// Sim seconds per wall second between two states, from their publish wall clocks; -1 when the
// states are the same or out of order.
double RealtimeFactor(const hbmpc_msgs::robot_state_t& earlier,
                      const hbmpc_msgs::robot_state_t& later);

}  // namespace hbmpc::viewer
