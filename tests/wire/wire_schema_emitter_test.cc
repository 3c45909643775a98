#include "wire/wire_schema_emitter.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "wire/lcm_schema_parser.h"

namespace hbmpc::wire {
namespace {

TEST(WireSchemaEmitter, EmitsOneSpecialisationPerStruct) {
  const std::string header = EmitWireSchemaHeader(
      ParseLcm("package p.q; struct s_t { int32_t n; double v[n][3]; string name; }", "s.lcm"));
  EXPECT_NE(header.find("namespace p::q {\nclass s_t;\n}"), std::string::npos) << header;
  EXPECT_NE(header.find("struct WireSchemaOf<::p::q::s_t>"), std::string::npos) << header;
  EXPECT_NE(header.find("{\"n\", WireType::kInt32, 0, {}}"), std::string::npos) << header;
  // v's first dimension is field 0 (n), its second the literal 3.
  EXPECT_NE(header.find("{\"v\", WireType::kDouble, 2, {WireDim{true, 0}, WireDim{false, 3}}}"),
            std::string::npos)
      << header;
  EXPECT_NE(header.find("{\"name\", WireType::kString, 0, {}}"), std::string::npos) << header;
  EXPECT_NE(header.find("\"p.q.s_t\""), std::string::npos) << header;
  EXPECT_NE(header.find("kFields, 3}"), std::string::npos) << header;
}

TEST(WireSchemaEmitter, RejectsWhatTheTablesCannotHold) {
  EXPECT_THROW(
      EmitWireSchemaHeader(ParseLcm("struct s { int8_t n; double v[n][n][n][n][n]; }", "s.lcm")),
      std::runtime_error);
  EXPECT_THROW(EmitWireSchemaHeader(ParseLcm("struct s { }", "s.lcm")), std::runtime_error);
  EXPECT_THROW(EmitWireSchemaHeader(ParseLcm("struct s { double v[3000000000]; }", "s.lcm")),
               std::runtime_error);
  EXPECT_NO_THROW(
      EmitWireSchemaHeader(ParseLcm("struct s { int8_t n; double v[n][n][n][n]; }", "s.lcm")));
}

}  // namespace
}  // namespace hbmpc::wire
