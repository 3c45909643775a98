#pragma once
// What scenario tests that drive `hbmpc run` share: a per-process scratch folder, reading a file
// whole, and running a scenario to its end.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "tests/support/process.h"

namespace hbmpc::testing {

// $TMPDIR/hbmpc_<name>_<pid>: one folder per test process, so parallel tests never share one.
inline std::filesystem::path ScratchRoot(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("hbmpc_" + name + "_" + std::to_string(getpid()));
}

inline std::string Slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

inline nlohmann::json ReadJson(const std::filesystem::path& path) {
  return nlohmann::json::parse(Slurp(path));
}

// Writes DIR/scenario.yaml and starts `hbmpc run` on it: results in DIR/out, its output in
// DIR/hbmpc.log.
inline std::unique_ptr<Process> StartRun(const std::filesystem::path& dir,
                                         const std::string& yaml) {
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "scenario.yaml") << yaml;
  return std::make_unique<Process>(
      std::vector<std::string>{BinPath("hbmpc"), "run", (dir / "scenario.yaml").string(), "--out",
                               (dir / "out").string(), "--quiet"},
      (dir / "hbmpc.log").string());
}

// StartRun to the end (at most 300 s): its exit status, -1 if it did not end.
inline int RunToEnd(const std::filesystem::path& dir, const std::string& yaml) {
  return StartRun(dir, yaml)->Wait(300).value_or(-1);
}

}  // namespace hbmpc::testing
