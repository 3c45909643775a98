#pragma once
// The subset of the LCM type language this project uses, as parsed from .lcm files: one package,
// structs of primitive members (scalars, fixed/variable/multi-dimensional arrays) and constants.

#include <string>
#include <vector>

namespace hbmpc::wire {

struct LcmDimension {
  // A variable dimension names an earlier integer member; a fixed one is an integer literal.
  bool is_variable = false;
  // Exactly as written in the .lcm file: lcm-gen hashes this text.
  std::string size;
};

struct LcmMember {
  std::string type;  // primitive type name as written: "int32_t", "double", "string", ...
  std::string name;
  std::vector<LcmDimension> dimensions;
  int line = 0;
};

struct LcmConstant {
  std::string type;
  std::string name;
  std::string value;
};

struct LcmStruct {
  std::string package;  // dotted, e.g. "hbmpc_msgs"
  std::string name;
  std::vector<LcmMember> members;  // in declaration order (= wire order)
  std::vector<LcmConstant> constants;
  std::string source_file;
};

}  // namespace hbmpc::wire
