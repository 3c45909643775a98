#pragma once
// SIGINT/SIGTERM ask a process to finish its current step, report and exit cleanly.

namespace hbmpc::bus {

// Installs the handlers (idempotent).
void InstallStopSignals();
// True once SIGINT or SIGTERM was received.
bool StopRequested();

}  // namespace hbmpc::bus
