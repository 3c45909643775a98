// Build-time host tool: reads .lcm files and writes the wire-check schema header.
//   lcm_schema_gen OUTPUT.h INPUT.lcm...
// The output is rewritten only when its content changes, so dependants are not rebuilt needlessly.

#include <fstream>
#include <iostream>
#include <iterator>
#include <string>
#include <vector>

#include "wire/lcm_schema_parser.h"
#include "wire/wire_schema_emitter.h"

namespace {

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) {
    std::cerr << "usage: lcm_schema_gen OUTPUT.h INPUT.lcm...\n";
    return 2;
  }
  try {
    std::vector<hbmpc::wire::LcmStruct> structs;
    for (int i = 2; i < argc; ++i) {
      for (auto& def : hbmpc::wire::ParseLcm(ReadFile(argv[i]), argv[i])) {
        structs.push_back(std::move(def));
      }
    }
    const std::string header = hbmpc::wire::EmitWireSchemaHeader(structs);
    const std::string output = argv[1];
    if (std::ifstream(output).good() && ReadFile(output) == header) return 0;
    std::ofstream out(output, std::ios::binary | std::ios::trunc);
    out << header;
    if (!out) throw std::runtime_error("cannot write " + output);
  } catch (const std::exception& e) {
    std::cerr << "lcm_schema_gen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
