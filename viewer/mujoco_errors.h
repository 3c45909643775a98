#pragma once
// MuJoCo exits the process on an error (an OpenGL it cannot use, a bad model); the viewer logs the
// error first with what to check, so that a missing driver reads as such and not as a crash.

namespace hbmpc::viewer {

void RouteMuJoCoErrors();

}  // namespace hbmpc::viewer
