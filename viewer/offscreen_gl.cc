#include "viewer/offscreen_gl.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#include <GL/gl.h>

#include <cstring>
#include <sstream>

namespace hbmpc::viewer {
namespace {

constexpr const char* kInstallHint =
    "install Mesa's EGL and drivers (apt-get install libegl1 libegl-mesa0 libgl1-mesa-dri, or run "
    "scripts/setup)";

std::string EglErrorText(const std::string& step) {
  std::ostringstream s;
  s << "no OpenGL for offscreen rendering: " << step << " failed (EGL error 0x" << std::hex
    << eglGetError() << "); " << kInstallHint;
  return s.str();
}

bool HasClientExtension(const char* name) {
  const char* all = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  return all != nullptr && std::strstr(all, name) != nullptr;
}

// Mesa's surfaceless platform needs neither a display server nor a GPU device node.
EGLDisplay OpenDisplay() {
  if (HasClientExtension("EGL_MESA_platform_surfaceless")) {
    auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
        eglGetProcAddress("eglGetPlatformDisplayEXT"));
    if (get_platform_display != nullptr) {
      EGLDisplay d =
          get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (d != EGL_NO_DISPLAY) return d;
    }
  }
  return eglGetDisplay(EGL_DEFAULT_DISPLAY);
}

}  // namespace

std::string CurrentGlVersion() {
  // Looked up at run time like MuJoCo does, so the viewer links no libGL of its own.
  using GetString = const GLubyte* (*)(GLenum);
  auto get_string = reinterpret_cast<GetString>(eglGetProcAddress("glGetString"));
  if (get_string == nullptr) return "";
  const GLubyte* version = get_string(GL_VERSION);
  return version == nullptr ? "" : reinterpret_cast<const char*>(version);
}

OffscreenGl::OffscreenGl() {
  EGLDisplay display = OpenDisplay();
  if (display == EGL_NO_DISPLAY) throw GlUnavailable(EglErrorText("eglGetDisplay"));
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    throw GlUnavailable(EglErrorText("eglInitialize"));
  }
  display_ = display;
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint count = 0;
  if (!eglChooseConfig(display, attributes, &config, 1, &count) || count < 1) {
    const std::string why = EglErrorText("eglChooseConfig (8-bit RGBA, 24-bit depth, OpenGL)");
    eglTerminate(display);
    throw GlUnavailable(why);
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    const std::string why = EglErrorText("eglBindAPI(EGL_OPENGL_API)");
    eglTerminate(display);
    throw GlUnavailable(why);
  }
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, nullptr);
  if (context == EGL_NO_CONTEXT) {
    const std::string why = EglErrorText("eglCreateContext");
    eglTerminate(display);
    throw GlUnavailable(why);
  }
  context_ = context;
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    const std::string why = EglErrorText("eglMakeCurrent (without a surface)");
    eglDestroyContext(display, context);
    eglTerminate(display);
    throw GlUnavailable(why);
  }
  const std::string gl = CurrentGlVersion();
  if (gl.empty()) {
    eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(display, context);
    eglTerminate(display);
    throw GlUnavailable(std::string("no OpenGL for offscreen rendering: the EGL context has no ") +
                        "OpenGL version; " + kInstallHint);
  }
  const char* vendor = eglQueryString(display, EGL_VENDOR);
  description_ = "EGL " + std::to_string(major) + "." + std::to_string(minor) + " (" +
                 (vendor ? vendor : "unknown vendor") + "), OpenGL " + gl;
}

OffscreenGl::~OffscreenGl() {
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

}  // namespace hbmpc::viewer
