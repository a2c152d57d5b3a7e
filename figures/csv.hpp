// The numbers a figure plots, written as CSV beside it (atomic; RFC 4180 quoting).
#pragma once
#include <string>
#include <vector>

namespace cslens::figures {

class Csv {
 public:
  explicit Csv(std::vector<std::string> header);
  Csv& row(const std::vector<std::string>& cells);  // throws std::invalid_argument on a width mismatch
  void write(const std::string& path) const;         // atomic
  size_t rows() const { return rows_.size(); }

 private:
  std::vector<std::string> header_;
  std::vector<std::vector<std::string>> rows_;
};

std::string num(double v);  // "%.6g"; NaN as "nan"
std::string num(int v);

}  // namespace cslens::figures
