// The viewer on a real recorded run: `hbmpc run` (Push, scripted planner, 1 s) records a log whose
// robot swings its arms and settles; frames of it are rendered offscreen (EGL, no display) at the
// sizes asked, are not blank, and differ between distant times. Without OpenGL, a display or
// ffmpeg the viewer exits with an error that says so. Where xvfb-run is installed the live
// viewer draws the log replayed onto a bus.

#include <gtest/gtest.h>
#include <stdlib.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <lcm/lcm-cpp.hpp>
#include <string>
#include <thread>

#include "logger/decoded_log.h"
#include "tests/support/bus_wait.h"
#include "tests/support/process.h"
#include "viewer/image.h"
#include "viewer/log_renderer.h"
#include "viewer/log_timeline.h"

namespace hbmpc::viewer {
namespace {

namespace fs = std::filesystem;
using testing::BinPath;
using testing::Process;

// Bounds far from both sides: the first and last 160x120 frames of this run measured a variance of
// about 2700 (floor checker, robot, table) and a mean absolute difference of about 12 per channel
// value; a blank frame has variance 0, and the same moment drawn twice differs by exactly 0.
constexpr double kMinVariance = 200.0;
constexpr double kMinDifference = 0.5;

fs::path TestDir(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("viewer_scenario_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string ReadText(const fs::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

int RunToEnd(std::vector<std::string> argv, const fs::path& log, double timeout_s = 300) {
  Process p(std::move(argv), log.string());
  return p.Wait(timeout_s).value_or(-1);
}

bool OnPath(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

// Sets an environment variable for the children started in its scope (posix_spawn passes
// environ on), and restores it.
class ScopedEnv {
 public:
  ScopedEnv(const char* name, const char* value) : name_(name) {
    if (const char* old = std::getenv(name)) old_ = old;
    if (value == nullptr) {
      unsetenv(name);
    } else {
      setenv(name, value, 1);
    }
  }
  ~ScopedEnv() {
    if (old_) {
      setenv(name_.c_str(), old_->c_str(), 1);
    } else {
      unsetenv(name_.c_str());
    }
  }

 private:
  std::string name_;
  std::optional<std::string> old_;
};

class ViewerOnARecordedRun : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(TestDir("run"));
    status_ =
        RunToEnd({BinPath("hbmpc"), "run", std::string(HBMPC_SOURCE_DIR) + "/scenarios/push.yaml",
                  "--set", "planner=scripted", "--set", "episode_seconds=1", "--out",
                  (*dir_ / "out").string(), "--quiet"},
                 *dir_ / "hbmpc.log");
  }
  static void TearDownTestSuite() { delete dir_; }
  void SetUp() override {
    ASSERT_EQ(status_, 0) << ReadText(*dir_ / "hbmpc.log");
    ASSERT_TRUE(fs::exists(log()));
  }
  static std::string log() { return (*dir_ / "out" / "run.lcmlog").string(); }
  static fs::path* dir_;
  static int status_;
};
fs::path* ViewerOnARecordedRun::dir_ = nullptr;
int ViewerOnARecordedRun::status_ = -1;

Image Panel(const Image& strip, int index, int width, int gap) {
  Image p(width, strip.height);
  for (int y = 0; y < strip.height; ++y) {
    std::copy_n(strip.Row(y) + 3 * index * (width + gap), 3 * width, p.Row(y));
  }
  return p;
}

TEST_F(ViewerOnARecordedRun, FramesHaveTheSizeAskedAreNotBlankAndDifferOverTime) {
  RenderOptions o;
  o.width = 160;
  o.height = 120;
  LogRenderer renderer(log(), o);
  const LogTimeline& tl = renderer.timeline();
  EXPECT_EQ(tl.scene(), "push");
  EXPECT_NEAR(tl.start_time(), 0.0, 1e-9);
  EXPECT_NEAR(tl.end_time(), 1.0, 0.05);
  const Image first = renderer.Frame(tl.start_time());
  const Image last = renderer.Frame(tl.end_time());
  EXPECT_EQ(first.width, 160);
  EXPECT_EQ(first.height, 120);
  EXPECT_EQ(first.rgb.size(), 160u * 120u * 3u);
  EXPECT_GT(PixelVariance(first), kMinVariance);
  EXPECT_GT(PixelVariance(last), kMinVariance);
  EXPECT_GT(MeanAbsDifference(first, last), kMinDifference);
  // The same moment twice is the same picture: the difference above is the motion, not noise.
  EXPECT_EQ(MeanAbsDifference(first, renderer.Frame(tl.start_time())), 0.0);
  EXPECT_THROW(renderer.Frame(tl.end_time() + 1.0), std::runtime_error);
}

TEST_F(ViewerOnARecordedRun, PlannedTracesAreDrawn) {
  RenderOptions with, without;
  with.width = without.width = 200;
  with.height = without.height = 150;
  without.traces = false;
  with.overlay = without.overlay = OverlayKind::kNone;
  const double t = 0.5;
  Image a, b;
  {
    LogRenderer r(log(), with);
    a = r.Frame(t);
  }
  {
    LogRenderer r(log(), without);
    b = r.Frame(t);
  }
  EXPECT_GT(MeanAbsDifference(a, b), 0.0) << "the scripted plans' traces changed no pixel";
}

TEST_F(ViewerOnARecordedRun, FilmstripIsOneRowOfSnapshots) {
  const fs::path dir = TestDir("filmstrip");
  const fs::path strip = dir / "strip.png";
  ASSERT_EQ(RunToEnd({BinPath("viewer"), "filmstrip", log(), "--times", "0,0.5,0.95", "--width",
                      "120", "--height", "160", "--out", strip.string()},
                     dir / "viewer.log"),
            0)
      << ReadText(dir / "viewer.log");
  const Image image = ReadPng(strip.string());
  constexpr int kGap = 8;
  EXPECT_EQ(image.width, 3 * 120 + 2 * kGap);
  EXPECT_EQ(image.height, 160);
  const Image first = Panel(image, 0, 120, kGap), last = Panel(image, 2, 120, kGap);
  EXPECT_GT(PixelVariance(first), kMinVariance);
  EXPECT_GT(PixelVariance(last), kMinVariance);
  EXPECT_GT(MeanAbsDifference(first, last), kMinDifference);
}

TEST_F(ViewerOnARecordedRun, RenderWritesOneFramePerPeriodOfSimTime) {
  const fs::path dir = TestDir("render");
  ASSERT_EQ(RunToEnd({BinPath("viewer"), "render", log(), "--out", (dir / "frames").string(),
                      "--fps", "4", "--width", "96", "--height", "64"},
                     dir / "viewer.log"),
            0)
      << ReadText(dir / "viewer.log");
  const LogTimeline tl(logger::LoadLog(log(), bus::Channels{}), log());
  const int expected =
      static_cast<int>(std::floor((tl.end_time() - tl.start_time()) * 4 + 1e-9)) + 1;
  int frames = 0;
  for (const auto& e : fs::directory_iterator(dir / "frames")) {
    const Image f = ReadPng(e.path().string());
    EXPECT_EQ(f.width, 96);
    EXPECT_EQ(f.height, 64);
    EXPECT_GT(PixelVariance(f), kMinVariance) << e.path();
    ++frames;
  }
  EXPECT_EQ(frames, expected);
  EXPECT_TRUE(fs::exists(dir / "frames" / "frame_000000.png"));
}

TEST_F(ViewerOnARecordedRun, WithoutOpenGlTheErrorSaysWhatToInstall) {
  const fs::path dir = TestDir("no_gl");
  // glvnd finds no vendor library: EGL has no driver, as on a machine without Mesa's EGL.
  ScopedEnv no_vendor("__EGL_VENDOR_LIBRARY_FILENAMES", "/nonexistent/egl_vendor.json");
  EXPECT_EQ(RunToEnd({BinPath("viewer"), "filmstrip", log(), "--times", "0", "--out",
                      (dir / "strip.png").string()},
                     dir / "viewer.log"),
            1);
  const std::string out = ReadText(dir / "viewer.log");
  EXPECT_NE(out.find("no OpenGL for offscreen rendering"), std::string::npos) << out;
  EXPECT_NE(out.find("libegl-mesa0"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir / "strip.png"));
}

TEST_F(ViewerOnARecordedRun, WithoutADisplayTheLiveViewerSaysWhatToDo) {
  const fs::path dir = TestDir("no_display");
  ScopedEnv no_x("DISPLAY", nullptr), no_wayland("WAYLAND_DISPLAY", nullptr);
  EXPECT_EQ(
      RunToEnd({BinPath("viewer"), "--lcm-url", testing::TestBusUrl(7931)}, dir / "viewer.log", 30),
      1);
  const std::string out = ReadText(dir / "viewer.log");
  EXPECT_NE(out.find("needs a display"), std::string::npos) << out;
  EXPECT_NE(out.find("xvfb-run"), std::string::npos) << out;
}

TEST_F(ViewerOnARecordedRun, Mp4NeedsFfmpegAndSaysSo) {
  const fs::path dir = TestDir("mp4");
  {
    ScopedEnv no_path("PATH", "/nonexistent");
    EXPECT_EQ(RunToEnd({BinPath("viewer"), "render", log(), "--out", (dir / "a.mp4").string(),
                        "--width", "64", "--height", "48"},
                       dir / "no_ffmpeg.log"),
              1);
  }
  const std::string out = ReadText(dir / "no_ffmpeg.log");
  EXPECT_NE(out.find("install ffmpeg"), std::string::npos) << out;
  EXPECT_EQ(out.find("rendering"), std::string::npos) << "found out only after starting: " << out;
  if (!OnPath("ffmpeg")) GTEST_SKIP() << "ffmpeg is not installed: the MP4 itself is not checked";
  ASSERT_EQ(RunToEnd({BinPath("viewer"), "render", log(), "--out", (dir / "b.mp4").string(),
                      "--fps", "10", "--width", "64", "--height", "48"},
                     dir / "ffmpeg.log"),
            0)
      << ReadText(dir / "ffmpeg.log");
  // An MP4 starts with an ftyp box after its 4-byte size.
  const std::string mp4 = ReadText(dir / "b.mp4");
  ASSERT_GT(mp4.size(), 8u);
  EXPECT_EQ(mp4.substr(4, 4), "ftyp");
}

// Counts every message on a bus (but LCM's own self-test) from a thread of its own.
class BusListener {
 public:
  explicit BusListener(const std::string& url) : lcm_(url) {
    lcm_.subscribe(".*", &BusListener::OnMessage, this);
    thread_ = std::thread([this] {
      while (!stop_) lcm_.handleTimeout(20);
    });
  }
  ~BusListener() {
    stop_ = true;
    thread_.join();
  }
  int64_t heard() const { return heard_; }

 private:
  void OnMessage(const lcm::ReceiveBuffer*, const std::string& channel) {
    if (channel != "LCM_SELF_TEST") ++heard_;
  }
  lcm::LCM lcm_;
  std::atomic<bool> stop_{false};
  std::atomic<int64_t> heard_{0};
  std::thread thread_;
};

int64_t EventsReplayed(const fs::path& replay_log) {
  const std::string text = ReadText(replay_log);
  const size_t at = text.rfind("replayed ");
  return at == std::string::npos ? -1 : std::stoll(text.substr(at + 9));
}

// The live viewer draws what it hears and says nothing: while it waits for a first state the bus
// stays silent, and while a run is replayed the bus carries exactly the replayed events.
TEST_F(ViewerOnARecordedRun, LiveViewerDrawsAReplayedRunUnderXvfbAndNeverPublishes) {
  if (!OnPath("xvfb-run")) GTEST_SKIP() << "xvfb-run is not installed (apt-get install xvfb)";
  const fs::path dir = TestDir("live");
  const std::string url = testing::TestBusUrl(7933);
  const fs::path snapshot = dir / "live.png";
  BusListener listener(url);
  Process viewer({"/usr/bin/xvfb-run", "-a", "-s", "-screen 0 640x480x24", BinPath("viewer"),
                  "live", "--lcm-url", url, "--width", "320", "--height", "240", "--snapshot",
                  snapshot.string(), "--wait", "120"},
                 (dir / "viewer.log").string());
  std::this_thread::sleep_for(std::chrono::seconds(3));  // Xvfb, the window, the scene
  ASSERT_TRUE(viewer.Running()) << ReadText(dir / "viewer.log");
  EXPECT_EQ(listener.heard(), 0) << "something was published while the viewer waited";
  // The viewer may join late: replay until it has drawn a state.
  int64_t replayed = 0;
  for (int i = 0; i < 20 && viewer.Running(); ++i) {
    const fs::path replay_log = dir / ("replay" + std::to_string(i) + ".log");
    ASSERT_EQ(RunToEnd({BinPath("logger"), "--lcm-url", url, "replay", log(), "--speed", "1"},
                       replay_log, 60),
              0)
        << ReadText(replay_log);
    replayed += EventsReplayed(replay_log);
  }
  ASSERT_EQ(viewer.Wait(60).value_or(-1), 0) << ReadText(dir / "viewer.log");
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  // Multicast on the loopback may drop under load, never add: at most what was replayed.
  EXPECT_GT(replayed, 0);
  EXPECT_LE(listener.heard(), replayed);
  const Image image = ReadPng(snapshot.string());
  EXPECT_EQ(image.width, 320);
  EXPECT_EQ(image.height, 240);
  EXPECT_GT(PixelVariance(image), kMinVariance);
}

}  // namespace
}  // namespace hbmpc::viewer
