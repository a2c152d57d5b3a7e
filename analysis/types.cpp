#include "analysis/types.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

namespace cslens::analysis {

std::vector<int> Labeling::counts() const {
  std::vector<int> c(names.size(), 0);  // (K)
  for (int code : codes) ++c[code];
  return c;
}

Labeling encode_labels(const std::vector<std::string>& text) {
  Labeling y;
  y.names = text;
  std::sort(y.names.begin(), y.names.end());
  y.names.erase(std::unique(y.names.begin(), y.names.end()), y.names.end());
  std::unordered_map<std::string, int> code;
  for (size_t k = 0; k < y.names.size(); ++k) code[y.names[k]] = static_cast<int>(k);
  y.codes.reserve(text.size());
  for (const auto& t : text) y.codes.push_back(code[t]);
  return y;
}

Labeling encode_ids(const std::vector<int>& ids) {
  std::vector<int> uniq = ids;
  std::sort(uniq.begin(), uniq.end());
  uniq.erase(std::unique(uniq.begin(), uniq.end()), uniq.end());
  Labeling y;
  for (int u : uniq) y.names.push_back(std::to_string(u));
  y.codes.reserve(ids.size());
  for (int id : ids)
    y.codes.push_back(static_cast<int>(std::lower_bound(uniq.begin(), uniq.end(), id) - uniq.begin()));
  return y;
}

void check_finite(const Points& x, const std::string& what) {
  for (Eigen::Index r = 0; r < x.rows(); ++r)
    for (Eigen::Index c = 0; c < x.cols(); ++c)
      if (!std::isfinite(x(r, c)))
        throw std::invalid_argument(what + ": non-finite value " + std::to_string(x(r, c)) +
                                    " at row " + std::to_string(r) + ", column " + std::to_string(c) +
                                    " (rows and columns count from 0)");
}

void check_count(const Points& x, const Labeling& y, const std::string& what) {
  if (x.rows() != y.n())
    throw std::invalid_argument(what + ": " + std::to_string(x.rows()) + " points but " +
                                std::to_string(y.n()) + " labels");
}

}  // namespace cslens::analysis
