#pragma once
// Scenario tests start the project's executables as real child processes.

#include <string>

#include "launcher/child_process.h"

namespace hbmpc::testing {

using Process = launcher::Process;

// $HBMPC_BIN_DIR/<name>, the build's binary folder.
inline std::string BinPath(const std::string& name) {
  return std::string(HBMPC_BIN_DIR) + "/" + name;
}

}  // namespace hbmpc::testing
