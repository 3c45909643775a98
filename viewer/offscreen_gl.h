#pragma once
// An OpenGL context with no window and no display server, for rendering logs offscreen: EGL on
// Mesa's surfaceless platform (software rendering through llvmpipe when there is no GPU), falling
// back to EGL's default display. MuJoCo renders into its own offscreen framebuffer, so the context
// needs no surface. See viewer/README.md for why EGL rather than Xvfb or OSMesa.

#include <stdexcept>
#include <string>

namespace hbmpc::viewer {

// No usable OpenGL: the message says what failed and what to install or set.
class GlUnavailable : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class OffscreenGl {
 public:
  // Creates the context and makes it current on this thread. Throws GlUnavailable.
  OffscreenGl();
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  // "EGL 1.5 (Mesa Project), OpenGL 4.5 (Core Profile) Mesa 22.3.6", for logs.
  const std::string& description() const { return description_; }

 private:
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  std::string description_;
};

// The version string of the current EGL-made OpenGL context, or "" when none is current: checked
// before MuJoCo sees the context, because MuJoCo exits the process on a context it cannot use.
std::string CurrentGlVersion();

}  // namespace hbmpc::viewer
