#pragma once
// Where the viewer looks from: by default a camera that tracks the robot's pelvis from the side
// (the robot walks along +x, so a side view shows the gait and the Push table); or one of the
// scene's own cameras by name.

#include <mujoco/mujoco.h>

#include <string>

namespace hbmpc::viewer {

struct CameraSpec {
  std::string name =
      "track";  // "track" (follow the robot), "free" (fixed look-at) or a scene camera
  std::string body = "pelvis";  // body that "track" follows and "free" starts at
  double distance = 3.5;        // m from the look-at point ("track", "free")
  double azimuth = 90.0;        // degrees: 90 looks along +y, from the robot's right side
  double elevation = -15.0;     // degrees: negative looks down
};

// Sets cam for spec and returns the body whose centre of mass the camera must look at before each
// frame (FollowBody), or -1. Throws std::runtime_error naming the camera or body when the model
// has none by that name, listing the scene's cameras.
//
// "track" is a free camera moved to the body each frame rather than MuJoCo's mjCAMERA_TRACKING,
// which moves by the body's displacement since the previous frame: that makes a frame depend on
// the frames drawn before it, and a log's frames must depend only on their time. Mouse rotation
// and zoom keep working on it.
int SetUpCamera(const mjModel* m, const CameraSpec& spec, mjvCamera* cam);

// Points cam at the centre of mass of body's subtree in d (positions must be up to date).
void FollowBody(const mjData* d, int body, mjvCamera* cam);

}  // namespace hbmpc::viewer
