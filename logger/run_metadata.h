#pragma once
// The run_metadata_t the recorder writes as a log's first event: what the caller knows (commit,
// configuration, seeds, run id) from flags, what the logger can find out itself (host, start time,
// versions).

#include <cstdint>
#include <string>
#include <vector>

#include "hbmpc_msgs/run_metadata_t.hpp"

namespace hbmpc::logger {

struct RunMetadataInput {
  std::string run_id;
  std::string git_commit;  // `git describe --dirty` output; a "-dirty" suffix sets git_dirty
  std::string config_yaml;
  std::vector<int64_t> seeds;
};

hbmpc_msgs::run_metadata_t MakeRunMetadata(const RunMetadataInput& input, int64_t start_utime);

// The whole text of a file; throws std::runtime_error naming the file when it cannot be read.
std::string ReadTextFile(const std::string& path);

}  // namespace hbmpc::logger
