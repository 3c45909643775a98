// bus::ParseJsonFlag: JSON flag values, and the one message a malformed one gets.
#include "bus/json_flag.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hbmpc::bus {
namespace {

TEST(JsonFlag, ParsesJsonAndNamesTheFlagWhenItIsNot) {
  EXPECT_EQ(ParseJsonFlag("--plant", "{\"friction\": 0.5}"), (nlohmann::json{{"friction", 0.5}}));
  try {
    ParseJsonFlag("--plant", "{\"friction\": 0.5");
    ADD_FAILURE() << "truncated JSON accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("--plant: not valid JSON (", 0), 0u) << what;
    EXPECT_NE(what.find("): {\"friction\": 0.5"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace hbmpc::bus
