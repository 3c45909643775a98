#include "logger/csv_table.h"

#include <cmath>
#include <cstdio>

namespace hbmpc::logger {
namespace {

std::string Quote(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

}  // namespace

std::string FormatDouble(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  return buf;
}

void CsvTable::Row::Set(const std::string& column, double value) {
  cells_.emplace_back(column, FormatDouble(value));
}

void CsvTable::Row::Set(const std::string& column, int64_t value) {
  cells_.emplace_back(column, std::to_string(value));
}

void CsvTable::Row::Set(const std::string& column, const std::string& text) {
  cells_.emplace_back(column, Quote(text));
}

void CsvTable::Row::SetArray(const std::string& prefix, const double* values, size_t n) {
  for (size_t i = 0; i < n; ++i) Set(prefix + "_" + std::to_string(i), values[i]);
}

void CsvTable::Add(const Row& row) {
  std::vector<std::pair<size_t, std::string>> cells;
  cells.reserve(row.cells_.size());
  for (const auto& [column, value] : row.cells_) {
    auto [it, inserted] = index_.emplace(column, columns_.size());
    if (inserted) columns_.push_back(column);
    cells.emplace_back(it->second, value);
  }
  rows_.push_back(std::move(cells));
}

void CsvTable::Write(std::ostream& out) const {
  for (size_t i = 0; i < columns_.size(); ++i) out << (i ? "," : "") << Quote(columns_[i]);
  out << "\n";
  std::vector<const std::string*> line(columns_.size());
  for (const auto& row : rows_) {
    std::fill(line.begin(), line.end(), nullptr);
    for (const auto& [column, value] : row) line[column] = &value;
    for (size_t i = 0; i < line.size(); ++i) {
      if (i) out << ",";
      if (line[i]) out << *line[i];
    }
    out << "\n";
  }
}

std::vector<std::string> SplitCsvLine(const std::string& line) {
  std::vector<std::string> cells(1);
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cells.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cells.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      cells.emplace_back();
    } else {
      cells.back() += c;
    }
  }
  return cells;
}

}  // namespace hbmpc::logger
