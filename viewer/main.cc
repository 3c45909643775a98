// viewer: watches an hbmpc run. `viewer [live]` draws a bus in a window as it runs; `viewer render`
// and `viewer filmstrip` draw a recorded log offscreen. See viewer/README.md.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "bus/channels.h"
#include "bus/logging.h"
#include "viewer/live_viewer.h"
#include "viewer/log_renderer.h"
#include "viewer/mujoco_errors.h"
#include "viewer/video.h"

namespace {

using namespace hbmpc;
using namespace hbmpc::viewer;

void AddCameraFlags(CLI::App* app, CameraSpec* camera) {
  app->add_option("--camera", camera->name,
                  "track (follow the robot), free (fixed look-at), or a scene camera's name")
      ->capture_default_str();
  app->add_option("--camera-body", camera->body, "body that track follows and free starts at")
      ->capture_default_str();
  app->add_option("--distance", camera->distance, "m from the look-at point")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app->add_option("--azimuth", camera->azimuth, "degrees; 90 looks along +y")
      ->capture_default_str();
  app->add_option("--elevation", camera->elevation, "degrees; negative looks down")
      ->capture_default_str();
}

void AddImageFlags(CLI::App* app, RenderOptions* o) {
  app->add_option("--width", o->width, "pixels")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--height", o->height, "pixels")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  app->add_option("--scene", o->scene, "scene name or MJCF path (default: the one the log names)");
  app->add_flag("!--no-traces", o->traces, "do not draw the planned torso and hand paths");
  AddCameraFlags(app, &o->camera);
}

// "live" is the default subcommand: `viewer --lcm-url X` means `viewer live --lcm-url X`.
std::vector<std::string> WithDefaultSubcommand(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  const bool asks_help = !args.empty() && (args[0] == "--help" || args[0] == "-h");
  if (!asks_help && (args.empty() || args[0].rfind("-", 0) == 0)) args.insert(args.begin(), "live");
  std::reverse(args.begin(), args.end());  // CLI11 parses a reversed vector
  return args;
}

int RenderVideo(const std::string& log_path, const RenderOptions& options, const std::string& out,
                double fps, double from, double to) {
  CheckFrameSink(out);
  LogRenderer renderer(log_path, options);
  spdlog::info("rendering offscreen with {}", renderer.gl_description());
  const LogTimeline& tl = renderer.timeline();
  const double start = std::isnan(from) ? tl.start_time() : from;
  const double end = std::isnan(to) ? tl.end_time() : to;
  if (end < start) throw std::runtime_error("--to must not be before --from");
  auto sink = MakeFrameSink(out, options.width, options.height, fps);
  const int frames = static_cast<int>(std::floor((end - start) * fps + 1e-9)) + 1;
  for (int i = 0; i < frames; ++i) sink->Add(renderer.Frame(start + i / fps));
  sink->Finish();
  spdlog::info("wrote {} frames of {:.2f}..{:.2f} s at {} fps to {}", frames, start, end, fps, out);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"viewer: watch an hbmpc run live, or render a recorded log offscreen"};
  app.require_subcommand(1);

  auto* live = app.add_subcommand("live", "draw the bus in a window (the default subcommand)");
  LiveOptions lo;
  bus::AddBusFlags(live, &lo.lcm_url, &lo.channels);
  live->add_option("--scene", lo.scene, "scene name or MJCF path (default: the episode's task)");
  live->add_option("--width", lo.width, "window width")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  live->add_option("--height", lo.height, "window height")
      ->check(CLI::Range(16, 8192))
      ->capture_default_str();
  live->add_flag("!--no-traces", lo.traces, "do not draw the planned torso and hand paths");
  live->add_option("--snapshot", lo.snapshot,
                   "save the first frame that shows a state to this PNG, then exit (for checks)");
  live->add_option("--wait", lo.wait_s, "with --snapshot: give up after this many seconds")
      ->capture_default_str();
  AddCameraFlags(live, &lo.camera);

  auto* render = app.add_subcommand("render", "render LOG to an MP4 (ffmpeg) or a folder of PNGs");
  RenderOptions ro;
  std::string log_path, out;
  double fps = 30, from = NAN, to = NAN;
  render->add_option("LOG", log_path, "an LCM log written by hbmpc run")->required();
  render->add_option("--out", out, "X.mp4 (needs ffmpeg), or a folder for frame_NNNNNN.png")
      ->required();
  render->add_option("--fps", fps, "frames per second of sim time")
      ->check(CLI::Range(0.1, 1000.0))
      ->capture_default_str();
  render->add_option("--from", from, "first frame's sim time (s; default: the episode's start)");
  render->add_option("--to", to, "last frame's sim time at most (s; default: the episode's end)");
  bool no_overlay = false;
  render->add_flag("--no-overlay", no_overlay, "no text over the scene");
  AddImageFlags(render, &ro);

  auto* filmstrip = app.add_subcommand("filmstrip", "a row of snapshots of LOG as one PNG");
  RenderOptions fo;
  fo.width = 480;
  fo.height = 540;
  fo.overlay = OverlayKind::kTimeOnly;
  std::vector<double> times;
  std::string strip_out;
  filmstrip->add_option("LOG", log_path, "an LCM log written by hbmpc run")->required();
  filmstrip->add_option("--times", times, "sim times (s), comma-separated: 0,1,2,3")
      ->required()
      ->delimiter(',');
  filmstrip->add_option("--out", strip_out, "PNG file to write")->required();
  AddImageFlags(filmstrip, &fo);

  try {
    app.parse(WithDefaultSubcommand(argc, argv));
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  bus::LogToStderr("viewer");
  RouteMuJoCoErrors();

  try {
    if (*live) return RunLiveViewer(lo);
    if (*render) {
      if (no_overlay) ro.overlay = OverlayKind::kNone;
      return RenderVideo(log_path, ro, out, fps, from, to);
    }
    if (*filmstrip) {
      LogRenderer renderer(log_path, fo);
      spdlog::info("rendering offscreen with {}", renderer.gl_description());
      WritePng(strip_out, Filmstrip(&renderer, times));
      spdlog::info("wrote {} ({} frames)", strip_out, times.size());
      return 0;
    }
  } catch (const GlUnavailable& e) {
    spdlog::error("{}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 2;
}
