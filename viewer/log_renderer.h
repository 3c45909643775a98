#pragma once
// Frames of a recorded run, rendered offscreen: the log's episode at any sim time, with the
// planned traces and the overlay as the live viewer draws them.

#include <memory>
#include <string>
#include <vector>

#include "model/model.h"
#include "viewer/camera.h"
#include "viewer/image.h"
#include "viewer/log_timeline.h"
#include "viewer/offscreen_gl.h"
#include "viewer/planned_trace.h"
#include "viewer/scene_renderer.h"

namespace hbmpc::viewer {

enum class OverlayKind { kFull, kTimeOnly, kNone };

struct RenderOptions {
  int width = 1280;
  int height = 720;
  CameraSpec camera;
  OverlayKind overlay = OverlayKind::kFull;
  bool traces = true;  // draw what the plan current at each frame predicts
  std::string scene;   // "": the scene the log names
};

class LogRenderer {
 public:
  // Loads the log, its scene and an offscreen OpenGL context. Throws GlUnavailable without
  // OpenGL, std::runtime_error for an unusable log or scene (the message names the fix).
  LogRenderer(const std::string& log_path, const RenderOptions& options);
  ~LogRenderer();

  const LogTimeline& timeline() const { return *timeline_; }
  const std::string& gl_description() const { return gl_->description(); }

  // The episode at sim time t (s since the reset). Throws when t is outside the episode.
  Image Frame(double t);

 private:
  RenderOptions options_;
  std::unique_ptr<LogTimeline> timeline_;
  model::ModelPtr model_;
  model::DataPtr data_;
  // The context first: it must outlive everything MuJoCo allocated in it.
  std::unique_ptr<OffscreenGl> gl_;
  std::unique_ptr<SceneRenderer> renderer_;
  std::unique_ptr<PlannedTrace> trace_;
};

// One frame per time (sim s since the reset), side by side with `gap` white pixels between them.
Image Filmstrip(LogRenderer* renderer, const std::vector<double>& times, int gap = 8);

}  // namespace hbmpc::viewer
