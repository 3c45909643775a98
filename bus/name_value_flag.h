#pragma once
// The processes' NAME=NUMBER flags (mpc_server --setting, task_manager --cost-param): one strict
// reading for all of them, so that a typo is an error at start rather than a number read up to it.

#include <map>
#include <string>
#include <string_view>
#include <vector>

namespace hbmpc::bus {

// The whole of `text` as a finite double, in the form std::from_chars reads (decimal or exponent
// notation, an optional leading '-'; no spaces, no '+', nothing after the number). Throws
// std::invalid_argument "<what>: '<text>' is not a finite number ..." otherwise ("1.5x", "",
// "nan", "inf", "1e999").
double ParseFiniteNumber(std::string_view text, std::string_view what);

struct NameValue {
  std::string name;
  double value = 0;
};

// One argument `arg` of flag `flag` (e.g. "--cost-param") as NAME=NUMBER. Throws
// std::invalid_argument naming the flag and the argument and saying what to write, for a missing
// '=', an empty name or a value ParseFiniteNumber refuses.
NameValue ParseNameValueFlag(std::string_view flag, std::string_view arg);

// Every argument of a repeated flag, by name; a later one for the same name replaces an earlier.
std::map<std::string, double> ParseNameValueFlags(std::string_view flag,
                                                  const std::vector<std::string>& args);

}  // namespace hbmpc::bus
