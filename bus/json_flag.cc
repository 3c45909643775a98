#include "bus/json_flag.h"

#include <stdexcept>

namespace hbmpc::bus {

nlohmann::json ParseJsonFlag(const std::string& flag, const std::string& text) {
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw std::invalid_argument(flag + ": not valid JSON (" + e.what() + "): " + text);
  }
}

}  // namespace hbmpc::bus
