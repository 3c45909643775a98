#include "viewer/log_renderer.h"

#include <cstdio>
#include <stdexcept>

#include "model/fingerprint.h"
#include "plan/plan_message.h"
#include "viewer/overlay.h"

namespace hbmpc::viewer {

LogRenderer::LogRenderer(const std::string& log_path, const RenderOptions& options)
    : options_(options) {
  const logger::DecodedLog log = logger::LoadLog(log_path, bus::Channels{});
  if (!log.file.error.empty()) throw std::runtime_error(log_path + ": " + log.file.error);
  timeline_ = std::make_unique<LogTimeline>(log, log_path);
  const std::string scene = options.scene.empty() ? timeline_->scene() : options.scene;
  if (scene.empty()) {
    throw std::runtime_error(log_path + ": the log names no scene (no run metadata or episode " +
                             "status); pass --scene stand|walk|push or an MJCF path");
  }
  model_ = model::LoadModel(model::ResolveScene(scene));
  const int64_t fingerprint = model::InterfaceFingerprint(model_.get());
  const int64_t logged = timeline_->At(timeline_->start_time()).state->model_fingerprint;
  if (logged != fingerprint) {
    throw std::runtime_error(log_path + ": its states come from a model with fingerprint " +
                             std::to_string(logged) + " but scene '" + scene + "' has " +
                             std::to_string(fingerprint) +
                             "; pass --scene with the scene the run used");
  }
  data_ = model::MakeData(model_.get());
  gl_ = std::make_unique<OffscreenGl>();
  renderer_ =
      std::make_unique<SceneRenderer>(model_.get(), options.width, options.height, options.camera);
  if (options.traces) trace_ = std::make_unique<PlannedTrace>(model_.get());
  // The first frame drawn in a new context comes out slightly different from every later one
  // (measured: about 1% of the values, by a few levels, spread over the floor): drawing one frame
  // first makes every frame a function of its time alone.
  ApplyState(model_.get(), *timeline_->At(timeline_->start_time()).state, data_.get());
  renderer_->RenderOffscreen(data_.get(), {}, {});
}

LogRenderer::~LogRenderer() {
  // MuJoCo's GL objects go before the context they live in.
  renderer_.reset();
  gl_.reset();
}

Image LogRenderer::Frame(double t) {
  const Moment m = timeline_->At(t);
  ApplyState(model_.get(), *m.state, data_.get());
  std::vector<Trace> traces;
  if (trace_ && m.plan != nullptr) {
    plan::Plan plan;
    // A logged plan that fails today's checks is not drawn rather than drawn wrong.
    if (plan::FromMessage(*m.plan, model_.get(), m.plan->model_fingerprint, &plan).ok()) {
      traces = trace_->Rollout(*m.state, plan);
    }
  }
  Overlay overlay;
  if (options_.overlay == OverlayKind::kFull) {
    overlay = MakeOverlay({m.state, m.status, m.planner_status, m.realtime_factor,
                           m.plan != nullptr ? m.plan->planner : ""});
  } else if (options_.overlay == OverlayKind::kTimeOnly) {
    char text[32];
    std::snprintf(text, sizeof(text), "%.2f s", m.state->time);
    overlay = Overlay{"t", text, ""};
  }
  renderer_->SetArrows(
      DisturbanceArrows(model_.get(), data_.get(), timeline_->disturbances(), m.state->time));
  return renderer_->RenderOffscreen(data_.get(), traces, overlay);
}

Image Filmstrip(LogRenderer* renderer, const std::vector<double>& times, int gap) {
  if (times.empty()) throw std::runtime_error("a filmstrip needs at least one time (--times)");
  // Every time checked before the first is drawn: a typo fails at once, not after minutes.
  for (const double t : times) renderer->timeline().At(t);
  std::vector<Image> frames;
  for (const double t : times) frames.push_back(renderer->Frame(t));
  return HStack(frames, gap);
}

}  // namespace hbmpc::viewer
