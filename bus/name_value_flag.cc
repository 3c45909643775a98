#include "bus/name_value_flag.h"

#include <charconv>
#include <cmath>
#include <stdexcept>
#include <system_error>
#include <utility>

namespace hbmpc::bus {

double ParseFiniteNumber(std::string_view text, std::string_view what) {
  double value = 0;
  const char* end = text.data() + text.size();
  const auto [stop, error] = std::from_chars(text.data(), end, value);
  // from_chars reads "nan" and "inf" too, and stops at the first character it cannot use.
  if (text.empty() || error != std::errc() || stop != end || !std::isfinite(value)) {
    throw std::invalid_argument(std::string(what) + ": '" + std::string(text) +
                                "' is not a finite number (write e.g. 0.5, -2 or 1e-3, nothing "
                                "before or after it)");
  }
  return value;
}

NameValue ParseNameValueFlag(std::string_view flag, std::string_view arg) {
  const std::string context = std::string(flag) + " " + std::string(arg);
  const size_t eq = arg.find('=');
  if (eq == std::string_view::npos) {
    throw std::invalid_argument(context + ": expected NAME=NUMBER, e.g. " + std::string(flag) +
                                " NAME=0.5");
  }
  if (eq == 0) {
    throw std::invalid_argument(context + ": the name before '=' is empty; write " +
                                std::string(flag) + " NAME=NUMBER");
  }
  NameValue out;
  out.name = std::string(arg.substr(0, eq));
  out.value = ParseFiniteNumber(arg.substr(eq + 1), context);
  return out;
}

std::map<std::string, double> ParseNameValueFlags(std::string_view flag,
                                                  const std::vector<std::string>& args) {
  std::map<std::string, double> values;
  for (const std::string& arg : args) {
    NameValue assignment = ParseNameValueFlag(flag, arg);
    values[std::move(assignment.name)] = assignment.value;
  }
  return values;
}

}  // namespace hbmpc::bus
