#pragma once
// The live viewer: subscribes to the states, plans, episode status and planner status of a bus and
// draws them in a GLFW window. It only listens — it never publishes, so it cannot change a run,
// and it can join or leave at any time. It runs at a lower CPU priority than the processes it
// watches and drops messages it has no time for rather than queueing them.

#include <string>

#include "bus/channels.h"
#include "viewer/camera.h"

namespace hbmpc::viewer {

struct LiveOptions {
  std::string lcm_url;  // "": LCM's default bus
  bus::Channels channels;
  std::string scene;  // "": the scene of the task the episode status names
  int width = 1280;
  int height = 720;
  bool traces = true;
  CameraSpec camera;
  std::string snapshot;  // non-empty: save the first frame showing a state here, then exit
  double wait_s = 30;    // with a snapshot: how long to wait for a state
};

// Returns the exit status: 0 when the window was closed (or the snapshot written), 1 when no
// state came in time for a snapshot. Throws std::runtime_error without a display or OpenGL, with
// what to do instead.
int RunLiveViewer(const LiveOptions& options);

}  // namespace hbmpc::viewer
