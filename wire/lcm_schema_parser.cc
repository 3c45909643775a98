#include "wire/lcm_schema_parser.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <stdexcept>

namespace hbmpc::wire {
namespace {

constexpr std::array<std::string_view, 4> kIntegerTypes = {"int8_t", "int16_t", "int32_t",
                                                           "int64_t"};
constexpr std::array<std::string_view, 5> kOtherPrimitives = {"float", "double", "boolean", "byte",
                                                              "string"};

enum class TokenKind { kIdentifier, kNumber, kPunct, kEnd };

struct Token {
  TokenKind kind = TokenKind::kEnd;
  std::string text;
  int line = 0;
};

bool IsIdentStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool IsIdentChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }
bool IsDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

class Lexer {
 public:
  Lexer(std::string_view text, const std::string& file) : text_(text), file_(file) {}

  Token Next() {
    SkipSpaceAndComments();
    Token token;
    token.line = line_;
    if (pos_ >= text_.size()) return token;
    const char c = text_[pos_];
    if (IsIdentStart(c)) {
      token.kind = TokenKind::kIdentifier;
      // Dots join package and qualified type names ("a.b.c").
      while (pos_ < text_.size() && (IsIdentChar(text_[pos_]) || text_[pos_] == '.')) {
        token.text += text_[pos_++];
      }
    } else if (IsDigit(c) || ((c == '-' || c == '+' || c == '.') && pos_ + 1 < text_.size() &&
                              (IsDigit(text_[pos_ + 1]) || text_[pos_ + 1] == '.'))) {
      token.kind = TokenKind::kNumber;
      token.text += text_[pos_++];
      while (pos_ < text_.size()) {
        const char d = text_[pos_];
        const bool exponent_sign = (d == '-' || d == '+') && !token.text.empty() &&
                                   (token.text.back() == 'e' || token.text.back() == 'E') &&
                                   token.text.find_first_of("xX") == std::string::npos;
        if (!IsIdentChar(d) && d != '.' && !exponent_sign) break;
        token.text += d;
        ++pos_;
      }
    } else {
      token.kind = TokenKind::kPunct;
      token.text = std::string(1, c);
      ++pos_;
    }
    return token;
  }

  [[noreturn]] void Fail(int line, const std::string& what) const {
    throw std::runtime_error(file_ + ":" + std::to_string(line) + ": " + what);
  }

 private:
  void SkipSpaceAndComments() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c == '\n') {
        ++line_;
        ++pos_;
      } else if (std::isspace(static_cast<unsigned char>(c))) {
        ++pos_;
      } else if (text_.substr(pos_, 2) == "//") {
        while (pos_ < text_.size() && text_[pos_] != '\n') ++pos_;
      } else if (text_.substr(pos_, 2) == "/*") {
        const int start_line = line_;
        const size_t end = text_.find("*/", pos_ + 2);
        if (end == std::string_view::npos) Fail(start_line, "unterminated /* comment");
        line_ +=
            static_cast<int>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                        text_.begin() + static_cast<std::ptrdiff_t>(end), '\n'));
        pos_ = end + 2;
      } else {
        return;
      }
    }
  }

  std::string_view text_;
  const std::string& file_;
  size_t pos_ = 0;
  int line_ = 1;
};

class Parser {
 public:
  Parser(std::string_view text, const std::string& file) : lexer_(text, file), file_(file) {
    Advance();
  }

  std::vector<LcmStruct> ParseFile() {
    std::vector<LcmStruct> structs;
    std::string package;
    if (IsWord("package")) {
      Advance();
      package = ExpectIdentifier("package name");
      ExpectPunct(";");
    }
    while (current_.kind != TokenKind::kEnd) {
      if (!IsWord("struct")) {
        lexer_.Fail(current_.line, "expected 'struct', found '" + current_.text +
                                       "' (only structs of primitive members are supported)");
      }
      Advance();
      structs.push_back(ParseStruct(package));
    }
    return structs;
  }

 private:
  LcmStruct ParseStruct(const std::string& package) {
    LcmStruct def;
    def.package = package;
    def.source_file = file_;
    def.name = ExpectIdentifier("struct name");
    ExpectPunct("{");
    while (!IsPunct("}")) {
      if (current_.kind == TokenKind::kEnd) lexer_.Fail(current_.line, "missing '}'");
      if (IsWord("const")) {
        Advance();
        ParseConstants(def);
      } else {
        ParseMembers(def);
      }
    }
    Advance();
    if (IsPunct(";")) Advance();
    return def;
  }

  void ParseConstants(LcmStruct& def) {
    const std::string type = ExpectIdentifier("constant type");
    if (!IsLcmPrimitive(type) || type == "string" || type == "byte" || type == "boolean") {
      lexer_.Fail(current_.line, "unsupported constant type '" + type + "'");
    }
    while (true) {
      LcmConstant constant;
      constant.type = type;
      constant.name = ExpectIdentifier("constant name");
      ExpectPunct("=");
      if (current_.kind != TokenKind::kNumber) {
        lexer_.Fail(current_.line, "expected a numeric value for constant " + constant.name);
      }
      constant.value = current_.text;
      Advance();
      CheckNameIsNew(def, constant.name, current_.line);
      def.constants.push_back(constant);
      if (!IsPunct(",")) break;
      Advance();
    }
    ExpectPunct(";");
  }

  void ParseMembers(LcmStruct& def) {
    const int type_line = current_.line;
    const std::string type = ExpectIdentifier("member type");
    if (!IsLcmPrimitive(type)) {
      lexer_.Fail(type_line, "member type '" + type +
                                 "' is not a primitive; nested LCM types are not supported");
    }
    while (true) {
      LcmMember member;
      member.type = type;
      member.line = current_.line;
      member.name = ExpectIdentifier("member name");
      while (IsPunct("[")) {
        Advance();
        member.dimensions.push_back(ParseDimension(def, member.name));
        ExpectPunct("]");
      }
      CheckNameIsNew(def, member.name, member.line);
      def.members.push_back(member);
      if (!IsPunct(",")) break;
      Advance();
    }
    ExpectPunct(";");
  }

  LcmDimension ParseDimension(const LcmStruct& def, const std::string& member_name) {
    LcmDimension dim;
    dim.size = current_.text;
    const int line = current_.line;
    if (current_.kind == TokenKind::kNumber) {
      if (!std::all_of(dim.size.begin(), dim.size.end(), IsDigit)) {
        lexer_.Fail(line, "array size of " + member_name + " must be a decimal integer literal");
      }
      dim.is_variable = false;
    } else if (current_.kind == TokenKind::kIdentifier) {
      // The count must be known when the decoder reaches the array: an earlier scalar integer.
      const auto it = std::find_if(def.members.begin(), def.members.end(),
                                   [&](const LcmMember& m) { return m.name == dim.size; });
      if (it == def.members.end() || !it->dimensions.empty() || !IsLcmIntegerType(it->type)) {
        lexer_.Fail(line, "array size '" + dim.size + "' of " + member_name +
                              " is not an earlier scalar integer member");
      }
      dim.is_variable = true;
    } else {
      lexer_.Fail(line, "expected an array size for " + member_name);
    }
    Advance();
    return dim;
  }

  void CheckNameIsNew(const LcmStruct& def, const std::string& name, int line) {
    const bool clash = std::any_of(def.members.begin(), def.members.end(),
                                   [&](const LcmMember& m) { return m.name == name; }) ||
                       std::any_of(def.constants.begin(), def.constants.end(),
                                   [&](const LcmConstant& c) { return c.name == name; });
    if (clash) lexer_.Fail(line, "duplicate name '" + name + "' in struct " + def.name);
  }

  std::string ExpectIdentifier(const std::string& what) {
    if (current_.kind != TokenKind::kIdentifier) {
      lexer_.Fail(current_.line, "expected " + what + ", found '" + current_.text + "'");
    }
    std::string text = current_.text;
    Advance();
    return text;
  }

  void ExpectPunct(const std::string& punct) {
    if (!IsPunct(punct)) {
      lexer_.Fail(current_.line, "expected '" + punct + "', found '" + current_.text + "'");
    }
    Advance();
  }

  bool IsWord(std::string_view word) const {
    return current_.kind == TokenKind::kIdentifier && current_.text == word;
  }
  bool IsPunct(std::string_view punct) const {
    return current_.kind == TokenKind::kPunct && current_.text == punct;
  }
  void Advance() { current_ = lexer_.Next(); }

  Lexer lexer_;
  const std::string& file_;
  Token current_;
};

}  // namespace

bool IsLcmIntegerType(std::string_view type) {
  return std::find(kIntegerTypes.begin(), kIntegerTypes.end(), type) != kIntegerTypes.end();
}

bool IsLcmPrimitive(std::string_view type) {
  return IsLcmIntegerType(type) || std::find(kOtherPrimitives.begin(), kOtherPrimitives.end(),
                                             type) != kOtherPrimitives.end();
}

std::vector<LcmStruct> ParseLcm(std::string_view text, const std::string& file_name) {
  return Parser(text, file_name).ParseFile();
}

}  // namespace hbmpc::wire
