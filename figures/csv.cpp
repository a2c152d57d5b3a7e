#include "figures/csv.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "core/atomic_file.hpp"

namespace cslens::figures {
namespace {
std::string quote(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) o += (c == '"') ? std::string("\"\"") : std::string(1, c);
  return o + "\"";
}
}  // namespace

Csv::Csv(std::vector<std::string> header) : header_(std::move(header)) {}

Csv& Csv::row(const std::vector<std::string>& cells) {
  if (cells.size() != header_.size())
    throw std::invalid_argument("csv: row of " + std::to_string(cells.size()) + " cells for " +
                                std::to_string(header_.size()) + " columns");
  rows_.push_back(cells);
  return *this;
}

void Csv::write(const std::string& path) const {
  ensure_parent_dir(path);
  AtomicFile af(path);
  {
    std::ofstream f(af.temp_path());
    if (!f) throw std::runtime_error("cannot write " + path);
    auto line = [&](const std::vector<std::string>& v) {
      for (size_t i = 0; i < v.size(); ++i) f << (i ? "," : "") << quote(v[i]);
      f << "\n";
    };
    line(header_);
    for (auto& r : rows_) line(r);
    f.close();
    if (f.fail()) throw std::runtime_error("cannot write " + path + " (disk full or not writable)");
  }
  af.commit();
}

std::string num(double v) {
  if (std::isnan(v)) return "nan";
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", v);
  return b;
}
std::string num(int v) { return std::to_string(v); }

}  // namespace cslens::figures
