#include "logger/run_metadata.h"

#include <mujoco/mujoco.h>
#include <unistd.h>

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace hbmpc::logger {

hbmpc_msgs::run_metadata_t MakeRunMetadata(const RunMetadataInput& input, int64_t start_utime) {
  hbmpc_msgs::run_metadata_t m{};
  m.utime = start_utime;
  m.run_id = input.run_id;
  m.git_commit = input.git_commit;
  const std::string dirty = "-dirty";
  m.git_dirty =
      input.git_commit.size() >= dirty.size() &&
      input.git_commit.compare(input.git_commit.size() - dirty.size(), dirty.size(), dirty) == 0;
  char host[256] = {};
  if (gethostname(host, sizeof(host) - 1) == 0) m.host = host;
  m.hbmpc_version = HBMPC_VERSION;
  m.mujoco_version = mj_versionString();
  m.config_yaml = input.config_yaml;
  m.seeds = input.seeds;
  m.num_seeds = static_cast<int32_t>(m.seeds.size());
  return m;
}

std::string ReadTextFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace hbmpc::logger
