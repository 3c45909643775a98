#pragma once
// A CSV table built row by row whose columns are the union of the rows' columns in first-seen
// order (messages with variable-length arrays give rows of different widths). Numbers are written
// with 17 significant digits, so parsing a cell gives back the exact double.

#include <map>
#include <ostream>
#include <string>
#include <vector>

namespace hbmpc::logger {

class CsvTable {
 public:
  class Row {
   public:
    void Set(const std::string& column, double value);
    void Set(const std::string& column, int64_t value);
    void Set(const std::string& column, const std::string& text);
    void SetArray(const std::string& prefix, const double* values, size_t n);

   private:
    friend class CsvTable;
    std::vector<std::pair<std::string, std::string>> cells_;
  };

  void Add(const Row& row);
  size_t rows() const { return rows_.size(); }
  void Write(std::ostream& out) const;

 private:
  std::vector<std::string> columns_;
  std::map<std::string, size_t> index_;
  std::vector<std::vector<std::pair<size_t, std::string>>> rows_;
};

// 17 significant digits ("nan", "inf", "-inf" for non-finite values).
std::string FormatDouble(double value);
// Splits one CSV line (quoted cells may hold commas and doubled quotes).
std::vector<std::string> SplitCsvLine(const std::string& line);

}  // namespace hbmpc::logger
