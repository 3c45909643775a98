#include "viewer/scene_renderer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

namespace hbmpc::viewer {
namespace {

// Room for the H1 and a Push scene (about 100 geoms) plus long traces.
constexpr int kMaxGeoms = 4000;
constexpr double kTraceWidth = 0.008;  // m

// Disturbance arrows (m): the shaft's and the head's radius, the head's length (at most half the
// arrow's).
constexpr double kArrowWidth = 0.015;
constexpr double kArrowHeadWidth = 0.04;
constexpr double kArrowHeadLength = 0.12;

}  // namespace

SceneRenderer::SceneRenderer(const mjModel* m, int width, int height, const CameraSpec& camera)
    : model_(m), width_(width), height_(height) {
  if (width < 16 || height < 16 || width > 8192 || height > 8192) {
    throw std::runtime_error("image size " + std::to_string(width) + "x" + std::to_string(height) +
                             " is outside 16..8192 pixels a side; pass other --width/--height");
  }
  follow_body_ = SetUpCamera(m, camera, &camera_);
  mjv_defaultOption(&option_);
  mjv_defaultScene(&scene_);
  mjv_makeScene(m, &scene_, kMaxGeoms);
  // MuJoCo sizes its offscreen buffer from the model's visual settings; a private copy of those
  // fields lets one model render at any size without being modified.
  mjModel sized = *m;
  sized.vis.global.offwidth = width;
  sized.vis.global.offheight = height;
  mjr_defaultContext(&context_);
  // Text about 1/30 of the height: readable on a filmstrip panel, not covering a small window.
  const int font = height < 480    ? mjFONTSCALE_100
                   : height < 1200 ? mjFONTSCALE_150
                                   : mjFONTSCALE_200;
  mjr_makeContext(&sized, &context_, font);
  if (context_.offWidth != width || context_.offHeight != height) {
    const std::string got =
        std::to_string(context_.offWidth) + "x" + std::to_string(context_.offHeight);
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("the OpenGL driver gave an offscreen buffer of " + got +
                             " instead of " + std::to_string(width) + "x" + std::to_string(height));
  }
}

SceneRenderer::~SceneRenderer() {
  mjr_freeContext(&context_);
  mjv_freeScene(&scene_);
}

void SceneRenderer::AddTrace(const Trace& trace) {
  static const mjtNum kNoSize[3] = {0, 0, 0};
  for (size_t i = 1; i < trace.points.size(); ++i) {
    if (scene_.ngeom >= scene_.maxgeom) return;  // a shortened trace beats a failed frame
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    mjv_initGeom(g, mjGEOM_CAPSULE, kNoSize, nullptr, nullptr, trace.rgba.data());
    const auto& a = trace.points[i - 1];
    const auto& b = trace.points[i];
    mjv_makeConnector(g, mjGEOM_CAPSULE, kTraceWidth, a[0], a[1], a[2], b[0], b[1], b[2]);
    g->category = mjCAT_DECOR;
    ++scene_.ngeom;
  }
}

void SceneRenderer::AddArrow(const Arrow& arrow) {
  static const mjtNum kNoSize[3] = {0, 0, 0};
  const auto& a = arrow.from;
  const auto& b = arrow.to;
  const double length = std::hypot(b[0] - a[0], b[1] - a[1], b[2] - a[2]);
  if (length < 1e-6) return;
  // A capsule shaft and a wider cylinder head: an mjGEOM_ARROW geom, made with
  // mjv_makeConnector or as MuJoCo makes its contact-force arrows, did not appear in the frames
  // rendered here (MuJoCo 2.2.2, EGL on Mesa), where capsules and cylinders do.
  const double head = std::min(kArrowHeadLength, 0.5 * length) / length;
  const std::array<double, 3> neck = {b[0] - head * (b[0] - a[0]), b[1] - head * (b[1] - a[1]),
                                      b[2] - head * (b[2] - a[2])};
  const struct {
    int type;
    double width;
    std::array<double, 3> from, to;
  } parts[2] = {{mjGEOM_CAPSULE, kArrowWidth, a, neck},
                {mjGEOM_CYLINDER, kArrowHeadWidth, neck, b}};
  for (const auto& part : parts) {
    if (scene_.ngeom >= scene_.maxgeom) return;
    mjvGeom* g = scene_.geoms + scene_.ngeom;
    mjv_initGeom(g, part.type, kNoSize, nullptr, nullptr, arrow.rgba.data());
    mjv_makeConnector(g, part.type, part.width, part.from[0], part.from[1], part.from[2],
                      part.to[0], part.to[1], part.to[2]);
    g->category = mjCAT_DECOR;
    ++scene_.ngeom;
  }
}

void SceneRenderer::Draw(mjData* d, mjrRect viewport, const std::vector<Trace>& traces,
                         const Overlay& overlay) {
  if (follow_body_ >= 0) FollowBody(d, follow_body_, &camera_);
  mjv_updateScene(model_, d, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
  for (const Trace& t : traces) AddTrace(t);
  for (const Arrow& a : arrows_) AddArrow(a);
  mjr_render(viewport, &scene_, &context_);
  if (!overlay.titles.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_TOPLEFT, viewport, overlay.titles.c_str(),
                overlay.values.c_str(), &context_);
  }
  if (!overlay.banner.empty()) {
    mjr_overlay(mjFONT_NORMAL, mjGRID_BOTTOMLEFT, viewport, overlay.banner.c_str(), nullptr,
                &context_);
  }
}

Image SceneRenderer::RenderOffscreen(mjData* d, const std::vector<Trace>& traces,
                                     const Overlay& overlay) {
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport = {0, 0, width_, height_};
  Draw(d, viewport, traces, overlay);
  return Read(viewport);
}

Image SceneRenderer::Read(mjrRect viewport) {
  Image bottom_up(viewport.width, viewport.height);
  mjr_readPixels(bottom_up.rgb.data(), nullptr, viewport, &context_);
  // OpenGL reads rows bottom first; images are top first.
  Image image(viewport.width, viewport.height);
  for (int y = 0; y < image.height; ++y) {
    std::memcpy(image.Row(y), bottom_up.Row(image.height - 1 - y),
                3 * static_cast<size_t>(image.width));
  }
  return image;
}

void SceneRenderer::UseWindowBuffer() { mjr_setBuffer(mjFB_WINDOW, &context_); }

}  // namespace hbmpc::viewer
