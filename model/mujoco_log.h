#pragma once
// MuJoCo prints its warnings and errors to stdout; processes route them to the log (stderr)
// instead, so that stdout carries only results. A MuJoCo error is fatal: it is logged and the
// process exits with status 3 (MuJoCo cannot continue after one).

namespace hbmpc::model {

void RouteMuJoCoMessagesToLog();

}  // namespace hbmpc::model
