#pragma once
// Frames out of the viewer: an MP4 through an ffmpeg child process (optional at run time: only
// `render --out X.mp4` needs it), or a folder of numbered PNG files.

#include <memory>
#include <string>

#include "viewer/image.h"

namespace hbmpc::viewer {

class FrameSink {
 public:
  virtual ~FrameSink() = default;
  virtual void Add(const Image& frame) = 0;
  // Completes the output; throws std::runtime_error when it could not be written.
  virtual void Finish() = 0;
};

// ffmpeg's path on $PATH, or "" when it is not installed.
std::string FindFfmpeg();

// "*.mp4": H.264 through ffmpeg (throws, saying to install ffmpeg, when it is missing); anything
// else is a folder to fill with frame_000000.png, frame_000001.png, ...
// Throws what MakeFrameSink would for a missing ffmpeg, before any work is done.
void CheckFrameSink(const std::string& out);

std::unique_ptr<FrameSink> MakeFrameSink(const std::string& out, int width, int height, double fps);

}  // namespace hbmpc::viewer
