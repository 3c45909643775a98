#pragma once
// Scratch folders for reliability scenarios, and the check that a run left no process behind.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace hbmpc::reliability {

// A fresh folder per test case; every process of the case carries it in its flags.
inline std::string FreshDir(const std::string& name) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("hbmpc_rel_" + std::to_string(getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir.string();
}

inline std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// No live process other than this test names dir on its command line (zombies are not alive: they
// have an empty command line).
inline bool NothingLeftBehind(const std::string& dir) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    if (entry.path().filename() == std::to_string(getpid())) continue;
    if (Slurp(entry.path().string() + "/cmdline").find(dir) != std::string::npos) return false;
  }
  return true;
}

}  // namespace hbmpc::reliability
