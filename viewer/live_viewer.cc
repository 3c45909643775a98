#include "viewer/live_viewer.h"

#include <GLFW/glfw3.h>
#include <spdlog/spdlog.h>
#include <sys/resource.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <memory>
#include <optional>
#include <stdexcept>

#include "bus/bus.h"
#include "bus/clock.h"
#include "bus/rate_limited_log.h"
#include "bus/stop_signal.h"
#include "disturbances/message.h"
#include "hbmpc_msgs/episode_status_t.hpp"
#include "hbmpc_msgs/plan_t.hpp"
#include "hbmpc_msgs/planner_status_t.hpp"
#include "hbmpc_msgs/robot_state_t.hpp"
#include "model/fingerprint.h"
#include "model/model.h"
#include "model/scenes.h"
#include "plan/plan_message.h"
#include "viewer/overlay.h"
#include "viewer/planned_trace.h"
#include "viewer/scene_renderer.h"

namespace hbmpc::viewer {
namespace {

constexpr double kFramePeriod = 1.0 / 30;  // s; smooth enough to watch, cheap enough to share
// A trace is a rollout of the plan (about 30 ms for a 0.5 s Push plan on a loaded 2-core machine):
// redone at most this often, however fast plans come, so that it stays a small share of a core.
constexpr double kTracePeriod = 0.25;  // s
// Keep only the latest few messages: an old state is of no use to a viewer.
constexpr int kQueue = 4;
// Below the sim and the planner, so that on a loaded machine the viewer is what slows down.
constexpr int kNiceness = 10;

std::string glfw_error;  // the last GLFW error, for the message that reports a failure
void OnGlfwError(int code, const char* text) {
  char hex[16];
  std::snprintf(hex, sizeof(hex), "%#x", static_cast<unsigned>(code));
  glfw_error = std::string(text) + " (GLFW error " + hex + ")";
}

class Glfw {
 public:
  Glfw() {
    glfwSetErrorCallback(OnGlfwError);
    if (!glfwInit()) {
      throw std::runtime_error("the live viewer cannot open a window: " + glfw_error +
                               ". Set DISPLAY to a running X server (or run it under `xvfb-run "
                               "-a`), or draw a log offscreen with `viewer render` or `viewer "
                               "filmstrip`");
    }
  }
  ~Glfw() { glfwTerminate(); }
};

// Mouse handling as in MuJoCo's own viewer: left drag rotates, right drag moves, wheel zooms.
struct Mouse {
  bool left = false, right = false;
  double x = 0, y = 0;
  mjvCamera* camera = nullptr;
  const mjModel* model = nullptr;
};

void OnButton(GLFWwindow* w, int, int, int) {
  auto* m = static_cast<Mouse*>(glfwGetWindowUserPointer(w));
  m->left = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_LEFT) == GLFW_PRESS;
  m->right = glfwGetMouseButton(w, GLFW_MOUSE_BUTTON_RIGHT) == GLFW_PRESS;
  glfwGetCursorPos(w, &m->x, &m->y);
}

void OnMove(GLFWwindow* w, double x, double y) {
  auto* m = static_cast<Mouse*>(glfwGetWindowUserPointer(w));
  const double dx = x - m->x, dy = y - m->y;
  m->x = x;
  m->y = y;
  if ((!m->left && !m->right) || m->camera == nullptr) return;
  int width, height;
  glfwGetWindowSize(w, &width, &height);
  const int action = m->left ? mjMOUSE_ROTATE_V : mjMOUSE_MOVE_V;
  mjv_moveCamera(m->model, action, dx / height, dy / height, nullptr, m->camera);
}

void OnScroll(GLFWwindow* w, double, double dy) {
  auto* m = static_cast<Mouse*>(glfwGetWindowUserPointer(w));
  if (m->camera != nullptr)
    mjv_moveCamera(m->model, mjMOUSE_ZOOM, 0, -0.05 * dy, nullptr, m->camera);
}

// What the viewer draws: the scene's model and everything derived from it.
struct Scene {
  std::string name;
  model::ModelPtr model;
  model::DataPtr data;
  int64_t fingerprint = 0;
  std::unique_ptr<SceneRenderer> renderer;
  std::unique_ptr<PlannedTrace> trace;
};

// A name from a message, fit to quote in a log line: at most 64 bytes, anything but printable
// ASCII shown as '?', so that a hostile one can neither flood the log nor write to the terminal.
std::string Quoted(const std::string& name) {
  constexpr size_t kMax = 64;
  std::string out = "'";
  for (size_t i = 0; i < name.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    out += c >= 0x20 && c < 0x7f ? static_cast<char>(c) : '?';
  }
  out += name.size() > kMax ? "'…" : "'";
  return out;
}

// path: the scene file, from model::ShippedScene for a task named on the bus, from
// model::ResolveScene for --scene only.
std::unique_ptr<Scene> LoadScene(const std::string& name, const std::string& path,
                                 const LiveOptions& o) {
  auto s = std::make_unique<Scene>();
  s->name = name;
  s->model = model::LoadModel(path);
  s->data = model::MakeData(s->model.get());
  s->fingerprint = model::InterfaceFingerprint(s->model.get());
  s->renderer = std::make_unique<SceneRenderer>(s->model.get(), o.width, o.height, o.camera);
  s->renderer->UseWindowBuffer();
  if (o.traces) s->trace = std::make_unique<PlannedTrace>(s->model.get());
  spdlog::info("drawing scene '{}'", name);
  return s;
}

}  // namespace

int RunLiveViewer(const LiveOptions& o) {
  if (setpriority(PRIO_PROCESS, 0, kNiceness) != 0) spdlog::debug("could not lower the priority");
  const char* display = std::getenv("DISPLAY");
  const char* wayland = std::getenv("WAYLAND_DISPLAY");
  if ((display == nullptr || *display == '\0') && (wayland == nullptr || *wayland == '\0')) {
    throw std::runtime_error(
        "the live viewer needs a display, and neither DISPLAY nor WAYLAND_DISPLAY is set: run it "
        "on a desktop, over `ssh -X`, or under `xvfb-run -a`; or draw a log offscreen with "
        "`viewer render` or `viewer filmstrip`");
  }
  Glfw glfw;
  glfwWindowHint(GLFW_SAMPLES, 4);
  GLFWwindow* window = glfwCreateWindow(o.width, o.height, "hbmpc viewer", nullptr, nullptr);
  if (window == nullptr) {
    throw std::runtime_error("the live viewer cannot create an OpenGL window: " + glfw_error +
                             ". Check the OpenGL driver (`glxinfo -B`), or run scripts/setup");
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(0);  // paced by kFramePeriod, not by the display

  bus::Bus bus(o.lcm_url.empty() ? bus::DefaultLcmUrl() : o.lcm_url);
  std::optional<hbmpc_msgs::robot_state_t> state;
  std::optional<hbmpc_msgs::episode_status_t> status;
  std::optional<hbmpc_msgs::planner_status_t> planner_status;
  std::optional<hbmpc_msgs::plan_t> plan;
  std::deque<hbmpc_msgs::robot_state_t> recent;  // the last second, for the real-time factor
  bool new_plan = false;
  bus.Subscribe<hbmpc_msgs::robot_state_t>(
      o.channels.state, "state",
      [&](const hbmpc_msgs::robot_state_t& m) {
        if (state && m.episode_id != state->episode_id) recent.clear();
        state = m;
        recent.push_back(m);
        while (recent.size() > 2 && recent.front().time < m.time - 1.0) recent.pop_front();
      },
      kQueue);
  // The status's task picks the scene to draw: only a shipped scene's name is taken; any other
  // (a path, an unknown name) is counted and the message ignored, so the last good status and the
  // scene drawn stay as they were.
  bus::RateLimitedLog rejections;
  bus.Subscribe<hbmpc_msgs::episode_status_t>(
      o.channels.episode_status, "status",
      [&](const hbmpc_msgs::episode_status_t& m) {
        if (!model::ShippedScene(m.task)) {
          bus.counters().Increment("status_rejected_unknown_task");
          rejections.Warn("status_rejected_unknown_task",
                          "ignored an episode status naming task " + Quoted(m.task) +
                              ", which is none of the shipped scenes (" +
                              model::ShippedSceneNames() + ")");
          return;
        }
        status = m;
      },
      kQueue);
  bus.Subscribe<hbmpc_msgs::planner_status_t>(
      o.channels.planner_status, "planner_status",
      [&](const hbmpc_msgs::planner_status_t& m) { planner_status = m; }, kQueue);
  bus.Subscribe<hbmpc_msgs::plan_t>(
      o.channels.plan, "plan",
      [&](const hbmpc_msgs::plan_t& m) {
        plan = m;
        new_plan = true;
      },
      kQueue);
  // The disturbances of the episode drawn, the recent ones only: an arrow lasts a fraction of a
  // second, and a stream of kicks must not grow without bound.
  std::deque<hbmpc_msgs::disturbance_t> disturbances;
  bus.Subscribe<hbmpc_msgs::disturbance_t>(
      o.channels.disturbance, "disturbance",
      [&](const hbmpc_msgs::disturbance_t& m) {
        if (const std::string why = disturbances::CheckMessage(m); !why.empty()) {
          bus.counters().Increment("disturbance_rejected_inconsistent");
          rejections.Warn("disturbance_rejected_inconsistent", "ignored a disturbance: " + why);
          return;
        }
        if (!disturbances.empty() && disturbances.back().episode_id != m.episode_id) {
          disturbances.clear();
        }
        disturbances.push_back(m);
        while (disturbances.size() > 16) disturbances.pop_front();
      },
      kQueue);
  spdlog::info("watching {} (listening only)", bus.url());

  Mouse mouse;
  glfwSetWindowUserPointer(window, &mouse);
  glfwSetMouseButtonCallback(window, OnButton);
  glfwSetCursorPosCallback(window, OnMove);
  glfwSetScrollCallback(window, OnScroll);

  bus::InstallStopSignals();
  std::unique_ptr<Scene> scene;
  if (!o.scene.empty()) scene = LoadScene(o.scene, model::ResolveScene(o.scene), o);
  std::vector<Trace> traces;
  const double started = bus::MonotonicSeconds();
  double next_frame = started;
  double next_trace = started;
  int exit_status = 0;
  while (!glfwWindowShouldClose(window) && !bus::StopRequested()) {
    // Wait for messages until the next frame is due: the bus is read as it fills, never in bursts.
    bus.HandleFor(std::max(0.0, next_frame - bus::MonotonicSeconds()));
    if (bus::MonotonicSeconds() < next_frame) continue;
    next_frame += kFramePeriod;
    if (next_frame < bus::MonotonicSeconds()) next_frame = bus::MonotonicSeconds() + kFramePeriod;
    glfwPollEvents();

    // Follow the episode to its task's scene unless told which scene to draw.
    if (o.scene.empty() && status && (!scene || scene->name != status->task)) {
      // The subscription let through only shipped names, so the lookup cannot fail here.
      const std::optional<std::string> path = model::ShippedScene(status->task);
      if (path) {
        scene = LoadScene(status->task, *path, o);
        traces.clear();
      }
    }
    if (!scene) {
      // Nothing to draw until an episode names its task; keep the window responsive meanwhile.
      glfwSwapBuffers(window);
      if (!o.snapshot.empty() && bus::MonotonicSeconds() - started > o.wait_s) break;
      continue;
    }
    mouse.camera = scene->renderer->camera();
    mouse.model = scene->model.get();
    Overlay overlay;
    const bool state_fits = state && state->model_fingerprint == scene->fingerprint;
    if (state_fits) {
      ApplyState(scene->model.get(), *state, scene->data.get());
      if (new_plan && scene->trace && plan && bus::MonotonicSeconds() >= next_trace) {
        next_trace = bus::MonotonicSeconds() + kTracePeriod;
        plan::Plan p;
        if (plan::FromMessage(*plan, scene->model.get(), scene->fingerprint, &p).ok()) {
          traces = scene->trace->Rollout(*state, p);
        }
        new_plan = false;
      }
      std::vector<hbmpc_msgs::disturbance_t> of_episode;
      for (const auto& x : disturbances) {
        if (x.episode_id == state->episode_id) of_episode.push_back(x);
      }
      scene->renderer->SetArrows(
          DisturbanceArrows(scene->model.get(), scene->data.get(), of_episode, state->time));
      const double rtf = recent.size() >= 2 ? RealtimeFactor(recent.front(), recent.back()) : -1;
      overlay = MakeOverlay({&*state, status ? &*status : nullptr,
                             planner_status ? &*planner_status : nullptr, rtf,
                             plan ? plan->planner : ""});
    } else {
      scene->renderer->SetArrows({});
      overlay.titles = "waiting";
      overlay.values = "for states on " + o.channels.state;
      if (state) {
        overlay.banner =
            "the states come from another model than scene '" + scene->name + "': pass --scene";
      }
    }
    int width, height;
    glfwGetFramebufferSize(window, &width, &height);
    scene->renderer->Draw(scene->data.get(), {0, 0, width, height}, traces, overlay);
    if (!o.snapshot.empty() && state_fits) {
      WritePng(o.snapshot, scene->renderer->Read({0, 0, width, height}));
      spdlog::info("wrote {} ({}x{})", o.snapshot, width, height);
      break;
    }
    glfwSwapBuffers(window);
    if (!o.snapshot.empty() && bus::MonotonicSeconds() - started > o.wait_s) {
      spdlog::error("no state on {} of {} within {} s: nothing to snapshot", o.channels.state,
                    bus.url(), o.wait_s);
      exit_status = 1;
      break;
    }
  }
  if (!o.snapshot.empty() && !scene) {
    spdlog::error("no episode status on {} within {} s, and no --scene: nothing to draw",
                  o.channels.episode_status, o.wait_s);
    exit_status = 1;
  }
  // What was received and ignored, for whoever reads the log: the viewer publishes nothing, so this
  // line stands in for the rejected-message counters other processes' heartbeats carry.
  std::string counts;
  for (const auto& [name, value] : bus.counters().values()) {
    counts += (counts.empty() ? "" : ", ") + name + " " + std::to_string(value);
  }
  spdlog::info("counters: {}", counts.empty() ? "none" : counts);
  scene.reset();  // MuJoCo's GL objects go before the window's context
  glfwDestroyWindow(window);
  return exit_status;
}

}  // namespace hbmpc::viewer
