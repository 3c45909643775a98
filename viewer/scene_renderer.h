#pragma once
// Draws one moment of a scene with MuJoCo's renderer: the model at a state, planned traces as
// capsule chains, and a text overlay — into a window's framebuffer or MuJoCo's offscreen one.
// An OpenGL context must be current on the calling thread for the renderer's whole life.

#include <mujoco/mujoco.h>

#include <array>
#include <string>
#include <vector>

#include "viewer/camera.h"
#include "viewer/disturbance_arrows.h"
#include "viewer/image.h"

namespace hbmpc::viewer {

// A path in world coordinates (m), drawn as connected capsules.
struct Trace {
  std::vector<std::array<double, 3>> points;
  std::array<float, 4> rgba = {1.0f, 0.6f, 0.1f, 0.9f};
};

// Text drawn over the scene: `titles` and `values` are newline-separated columns (mjr_overlay).
struct Overlay {
  std::string titles;
  std::string values;
  std::string banner;  // one line at the bottom (a warning, the log's name); empty for none
};

class SceneRenderer {
 public:
  // Renders m (which must outlive the renderer) at offscreen size width × height; the window path
  // may draw at any size. Throws std::runtime_error for a bad camera or size.
  SceneRenderer(const mjModel* m, int width, int height, const CameraSpec& camera);
  ~SceneRenderer();
  SceneRenderer(const SceneRenderer&) = delete;
  SceneRenderer& operator=(const SceneRenderer&) = delete;

  // Draws d (positions and derived quantities up to date: mj_forward or mj_kinematics +
  // mj_comPos) into the current framebuffer's viewport.
  void Draw(mjData* d, mjrRect viewport, const std::vector<Trace>& traces, const Overlay& overlay);
  // Draws into MuJoCo's offscreen framebuffer and reads it back (top row first).
  Image RenderOffscreen(mjData* d, const std::vector<Trace>& traces, const Overlay& overlay);
  // Reads the current framebuffer's viewport back (top row first).
  Image Read(mjrRect viewport);
  // Arrows (disturbances) drawn in every later frame until set again.
  void SetArrows(std::vector<Arrow> arrows) { arrows_ = std::move(arrows); }
  // Selects the window's default framebuffer (live viewer) instead of the offscreen one.
  void UseWindowBuffer();

  mjvCamera* camera() { return &camera_; }
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  void AddTrace(const Trace& trace);
  void AddArrow(const Arrow& arrow);

  const mjModel* model_;
  int width_, height_;
  mjvCamera camera_;
  int follow_body_ = -1;  // the camera looks at this body's subtree each frame; -1: it does not
  mjvOption option_;
  mjvScene scene_;
  mjrContext context_;
  std::vector<Arrow> arrows_;
};

}  // namespace hbmpc::viewer
