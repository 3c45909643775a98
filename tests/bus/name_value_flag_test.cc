// The NAME=NUMBER flags of mpc_server (--setting) and task_manager (--cost-param): a whole finite
// number or an error naming the flag, the argument and what to write.
#include "bus/name_value_flag.h"

#include <gtest/gtest.h>

#include <map>
#include <stdexcept>
#include <string>

namespace hbmpc::bus {
namespace {

std::string ErrorOf(const std::string& arg) {
  try {
    ParseNameValueFlag("--cost-param", arg);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(NameValueFlag, ReadsTheNameAndTheWholeNumber) {
  const NameValue v = ParseNameValueFlag("--cost-param", "goal.speed=1.5");
  EXPECT_EQ(v.name, "goal.speed");
  EXPECT_EQ(v.value, 1.5);
  EXPECT_EQ(ParseNameValueFlag("--setting", "noise_std=-2e-3").value, -0.002);
  EXPECT_EQ(ParseNameValueFlag("--setting", "horizon=.35").value, 0.35);
  // What the launcher writes (17 significant digits) reads back bit for bit.
  EXPECT_EQ(ParseNameValueFlag("--setting", "horizon=0.10000000000000001").value, 0.1);
  EXPECT_EQ(ParseNameValueFlag("--setting", "x=1e-05").value, 1e-5);
  // Only the first '=' separates.
  EXPECT_EQ(ParseNameValueFlag("--setting", "a=3").name, "a");
}

TEST(NameValueFlag, RefusesAValueThatIsNotAWholeFiniteNumber) {
  for (const std::string value : {"1.5x", "", "nan", "NaN", "inf", "-inf", "1e999", " 1.5", "1.5 ",
                                  "+1.5", "0x10", "1,5", "=1", "one"}) {
    SCOPED_TRACE("'" + value + "'");
    const std::string message = ErrorOf("goal.speed=" + value);
    EXPECT_NE(message.find("--cost-param goal.speed=" + value + ": '" + value +
                           "' is not a finite number"),
              std::string::npos)
        << message;
    EXPECT_NE(message.find("write e.g. 0.5"), std::string::npos) << message;
  }
}

TEST(NameValueFlag, RefusesAMissingEqualsSignOrName) {
  std::string message = ErrorOf("goal.speed");
  EXPECT_NE(message.find("--cost-param goal.speed: expected NAME=NUMBER, e.g. --cost-param "
                         "NAME=0.5"),
            std::string::npos)
      << message;
  message = ErrorOf("=1.5");
  EXPECT_NE(message.find("--cost-param =1.5: the name before '=' is empty"), std::string::npos)
      << message;
}

TEST(NameValueFlag, ARepeatedFlagGivesEveryNameItsLastValue) {
  const std::map<std::string, double> values =
      ParseNameValueFlags("--setting", {"horizon=0.5", "seed=3", "horizon=-2e-3"});
  EXPECT_EQ(values, (std::map<std::string, double>{{"horizon", -2e-3}, {"seed", 3}}));
  EXPECT_TRUE(ParseNameValueFlags("--setting", {}).empty());
  try {
    ParseNameValueFlags("--cost-param", {"a=1", "b=2x"});
    ADD_FAILURE() << "b=2x accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("--cost-param b=2x: '2x' is not a finite number"),
              std::string::npos)
        << e.what();
  }
}

TEST(FiniteNumber, NamesWhatItReads) {
  EXPECT_EQ(ParseFiniteNumber("42", "x"), 42.0);
  try {
    ParseFiniteNumber("4 2", "--walk-speed");
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "--walk-speed: '4 2' is not a finite number (write e.g. 0.5, -2 or 1e-3, nothing "
              "before or after it)");
  }
}

}  // namespace
}  // namespace hbmpc::bus
