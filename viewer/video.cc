#include "viewer/video.h"

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <vector>

extern char** environ;

namespace hbmpc::viewer {
namespace {

namespace fs = std::filesystem;

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

class PngFolder : public FrameSink {
 public:
  explicit PngFolder(const std::string& dir) : dir_(dir) {
    std::error_code ec;
    fs::create_directories(dir_, ec);
    if (ec) throw std::runtime_error("cannot create the folder " + dir + ": " + ec.message());
  }
  void Add(const Image& frame) override {
    char name[32];
    std::snprintf(name, sizeof(name), "frame_%06d.png", count_++);
    WritePng((dir_ / name).string(), frame);
  }
  void Finish() override {}

 private:
  fs::path dir_;
  int count_ = 0;
};

// Raw RGB frames into ffmpeg's stdin; ffmpeg's own messages go to our stderr.
class FfmpegMp4 : public FrameSink {
 public:
  FfmpegMp4(const std::string& ffmpeg, const std::string& out, int width, int height, double fps)
      : out_(out), bytes_per_frame_(3 * static_cast<size_t>(width) * height) {
    if (width % 2 != 0 || height % 2 != 0) {
      throw std::runtime_error("an MP4 needs an even width and height (H.264 4:2:0), got " +
                               std::to_string(width) + "x" + std::to_string(height));
    }
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    std::ostringstream size, rate;
    size << width << "x" << height;
    rate << fps;
    const std::vector<std::string> args = {
        ffmpeg,     "-hide_banner", "-loglevel", "error",      "-y",       "-f",
        "rawvideo", "-pix_fmt",     "rgb24",     "-s",         size.str(), "-r",
        rate.str(), "-i",           "-",         "-an",        "-c:v",     "libx264",
        "-pix_fmt", "yuv420p",      "-movflags", "+faststart", out};
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    posix_spawn_file_actions_addclose(&actions, fds[1]);
    const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    close(fds[0]);
    if (rc != 0) {
      close(fds[1]);
      throw std::runtime_error("cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    // A dead ffmpeg must turn into an error message here, not a SIGPIPE that kills the viewer.
    signal(SIGPIPE, SIG_IGN);
    pipe_ = fds[1];
  }
  ~FfmpegMp4() override {
    if (pipe_ >= 0) close(pipe_);
    if (pid_ > 0) waitpid(pid_, nullptr, 0);
  }
  void Add(const Image& frame) override {
    if (frame.rgb.size() != bytes_per_frame_) {
      throw std::runtime_error("frame size changed while writing " + out_);
    }
    const uint8_t* p = frame.rgb.data();
    size_t left = frame.rgb.size();
    while (left > 0) {
      const ssize_t n = write(pipe_, p, left);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0)
        throw std::runtime_error("ffmpeg stopped taking frames for " + out_ +
                                 " (see its "
                                 "messages above)");
      p += n;
      left -= static_cast<size_t>(n);
    }
  }
  void Finish() override {
    close(pipe_);
    pipe_ = -1;
    int status = 0;
    waitpid(pid_, &status, 0);
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      throw std::runtime_error("ffmpeg failed to write " + out_ + " (see its messages above)");
    }
  }

 private:
  std::string out_;
  size_t bytes_per_frame_;
  pid_t pid_ = -1;
  int pipe_ = -1;
};

}  // namespace

std::string FindFfmpeg() {
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const std::string candidate = (dir.empty() ? "." : dir) + "/ffmpeg";
    if (access(candidate.c_str(), X_OK) == 0) return candidate;
  }
  return "";
}

void CheckFrameSink(const std::string& out) {
  if (EndsWith(out, ".mp4") && FindFfmpeg().empty()) {
    throw std::runtime_error("writing " + out + " needs ffmpeg, which is not on PATH: install " +
                             "ffmpeg (apt-get install ffmpeg, or scripts/setup), or pass " +
                             "--out FOLDER for PNG frames");
  }
}

std::unique_ptr<FrameSink> MakeFrameSink(const std::string& out, int width, int height,
                                         double fps) {
  CheckFrameSink(out);
  if (EndsWith(out, ".mp4")) {
    return std::make_unique<FfmpegMp4>(FindFfmpeg(), out, width, height, fps);
  }
  return std::make_unique<PngFolder>(out);
}

}  // namespace hbmpc::viewer
