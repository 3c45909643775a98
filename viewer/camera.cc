#include "viewer/camera.h"

#include <stdexcept>

namespace hbmpc::viewer {
namespace {

std::string SceneCameras(const mjModel* m) {
  std::string names;
  for (int i = 0; i < m->ncam; ++i) {
    const char* name = mj_id2name(m, mjOBJ_CAMERA, i);
    if (name == nullptr) continue;
    names += (names.empty() ? "" : ", ") + std::string(name);
  }
  return names.empty() ? "none" : names;
}

}  // namespace

int SetUpCamera(const mjModel* m, const CameraSpec& spec, mjvCamera* cam) {
  mjv_defaultCamera(cam);
  // "track" and "free" are ours even where a scene has a camera of the same name ("track" in the
  // shipped scenes): ours keeps the robot in frame whatever it does.
  if (spec.name == "track" || spec.name == "free") {
    const int body = mj_name2id(m, mjOBJ_BODY, spec.body.c_str());
    if (body < 0) {
      throw std::runtime_error("camera: the scene has no body '" + spec.body +
                               "' to follow; pass --camera-body with one of its bodies");
    }
    cam->type = mjCAMERA_FREE;
    cam->distance = spec.distance;
    cam->azimuth = spec.azimuth;
    cam->elevation = spec.elevation;
    for (int i = 0; i < 3; ++i) cam->lookat[i] = m->body_pos[3 * body + i];
    return spec.name == "track" ? body : -1;
  }
  const int id = mj_name2id(m, mjOBJ_CAMERA, spec.name.c_str());
  if (id < 0) {
    throw std::runtime_error("camera: '" + spec.name + "' is neither 'track', 'free' nor one of " +
                             "the scene's cameras (" + SceneCameras(m) + ")");
  }
  cam->type = mjCAMERA_FIXED;
  cam->fixedcamid = id;
  return -1;
}

void FollowBody(const mjData* d, int body, mjvCamera* cam) {
  for (int i = 0; i < 3; ++i) cam->lookat[i] = d->subtree_com[3 * body + i];
}

}  // namespace hbmpc::viewer
