#include "wire/lcm_schema_parser.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace hbmpc::wire {
namespace {

// The error message of a parse that must fail ("" if it did not fail).
std::string ParseError(const std::string& text) {
  try {
    ParseLcm(text, "x.lcm");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(LcmSchemaParser, ReadsPackageStructMembersAndConstants) {
  const auto structs = ParseLcm(R"(package a.b;
// line comment
/* block
   comment */ struct s_t {
  int64_t utime;   // trailing comment
  int32_t n, m;
  double v[n], w[3];
  float g[n][2][m];
  const int8_t ONE = 1, MINUS = -2;
  const double SCALE = 1.5e-3;
  const int64_t MASK = 0xff;
  string names[n];
}
struct second_t { boolean ok; byte raw[4]; };
)",
                                "x.lcm");
  ASSERT_EQ(structs.size(), 2u);
  const LcmStruct& s = structs[0];
  EXPECT_EQ(s.package, "a.b");
  EXPECT_EQ(s.name, "s_t");
  ASSERT_EQ(s.members.size(), 7u);
  EXPECT_EQ(s.members[0].name, "utime");
  EXPECT_EQ(s.members[0].line, 5);
  EXPECT_EQ(s.members[1].name, "n");
  EXPECT_EQ(s.members[2].name, "m");
  EXPECT_EQ(s.members[2].type, "int32_t");
  EXPECT_EQ(s.members[3].name, "v");
  ASSERT_EQ(s.members[3].dimensions.size(), 1u);
  EXPECT_TRUE(s.members[3].dimensions[0].is_variable);
  EXPECT_EQ(s.members[3].dimensions[0].size, "n");
  EXPECT_EQ(s.members[4].name, "w");
  EXPECT_EQ(s.members[4].type, "double");
  EXPECT_FALSE(s.members[4].dimensions[0].is_variable);
  EXPECT_EQ(s.members[4].dimensions[0].size, "3");
  const LcmMember& g = s.members[5];
  ASSERT_EQ(g.dimensions.size(), 3u);
  EXPECT_EQ(g.dimensions[0].size, "n");
  EXPECT_EQ(g.dimensions[1].size, "2");
  EXPECT_FALSE(g.dimensions[1].is_variable);
  EXPECT_EQ(g.dimensions[2].size, "m");
  EXPECT_EQ(s.members[6].type, "string");
  ASSERT_EQ(s.constants.size(), 4u);
  EXPECT_EQ(s.constants[1].name, "MINUS");
  EXPECT_EQ(s.constants[1].value, "-2");
  EXPECT_EQ(s.constants[2].value, "1.5e-3");
  EXPECT_EQ(s.constants[3].value, "0xff");
  EXPECT_EQ(structs[1].package, "a.b");
  ASSERT_EQ(structs[1].members.size(), 2u);
  EXPECT_EQ(structs[1].members[1].type, "byte");
}

TEST(LcmSchemaParser, RejectsNestedTypesWithTheLine) {
  const std::string error = ParseError("package p;\nstruct s {\n  other_t x;\n}\n");
  EXPECT_NE(error.find("x.lcm:3:"), std::string::npos) << error;
  EXPECT_NE(error.find("nested"), std::string::npos) << error;
}

TEST(LcmSchemaParser, RejectsDimensionsThatAreNotEarlierScalarIntegers) {
  EXPECT_NE(ParseError("struct s { double v[n]; int32_t n; }"), "");     // later
  EXPECT_NE(ParseError("struct s { double n; double v[n]; }"), "");      // not an integer
  EXPECT_NE(ParseError("struct s { int32_t n[2]; double v[n]; }"), "");  // an array
  EXPECT_NE(ParseError("struct s { const int32_t N = 2; double v[N]; }"), "");
  EXPECT_NE(ParseError("struct s { double v[-1]; }"), "");
  EXPECT_NE(ParseError("struct s { double v[1.5]; }"), "");
  EXPECT_EQ(ParseError("struct s { int8_t a; int16_t b; int64_t c; double v[a][b][c]; }"), "");
}

TEST(LcmSchemaParser, RejectsMalformedText) {
  EXPECT_NE(ParseError("struct s { int32_t a }"), "");              // missing ';'
  EXPECT_NE(ParseError("struct s { int32_t a; int64_t a; }"), "");  // duplicate
  EXPECT_NE(ParseError("struct s { int32_t a;"), "");               // missing '}'
  EXPECT_NE(ParseError("enum e { A = 1 };"), "");
  EXPECT_NE(ParseError("struct s { /* unterminated"), "");
  EXPECT_NE(ParseError("struct s { const string S = 1; }"), "");
}

TEST(LcmSchemaParser, KnowsThePrimitives) {
  for (const char* type : {"int8_t", "int16_t", "int32_t", "int64_t", "float", "double", "boolean",
                           "byte", "string"}) {
    EXPECT_TRUE(IsLcmPrimitive(type)) << type;
  }
  EXPECT_FALSE(IsLcmPrimitive("uint8_t"));
  EXPECT_TRUE(IsLcmIntegerType("int16_t"));
  EXPECT_FALSE(IsLcmIntegerType("byte"));
}

}  // namespace
}  // namespace hbmpc::wire
