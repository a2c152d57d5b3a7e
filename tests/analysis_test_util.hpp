// Shared helpers of the analysis tests: temporary directories, seeded random data, and a Python
// with scikit-learn (the CMake-found interpreter, else Debian's /usr/bin/python3).
#pragma once
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "analysis/types.hpp"
#include "temp_dir.hpp"

namespace cslens::analysis::test {

inline std::string temp_dir(const std::string& name) {
  return cslens_test::process_temp_dir(name).string();
}

// Gaussian blobs: K centres drawn in [-spread, spread]^D, unit-variance noise scaled per dimension.
inline Points blobs(int n, int d, int k, double spread, uint64_t seed, std::vector<int>* truth = nullptr) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  std::uniform_real_distribution<double> u(-spread, spread);
  Points c(k, d);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < d; ++j) c(i, j) = u(rng);
  Points x(n, d);
  if (truth) truth->resize(n);
  for (int i = 0; i < n; ++i) {
    int l = i % k;
    if (truth) (*truth)[i] = l;
    for (int j = 0; j < d; ++j) x(i, j) = c(l, j) + g(rng) * (1.0 + 0.3 * j);
  }
  return x;
}

// Anisotropic Gaussian points (distinct variances, so PCA axes are well defined).
inline Points gaussian(int n, int d, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0, 1);
  Points x(n, d);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < d; ++j) x(i, j) = g(rng) * (1.0 + 0.7 * j) + 0.1 * j;
  return x;
}

// Random labels with skewed class sizes: label = floor(K * u^2).
inline std::vector<int> random_labels(int n, int k, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<int> y(n);
  for (auto& v : y) {
    double t = u(rng);
    v = std::min(k - 1, static_cast<int>(k * t * t));
  }
  return y;
}

// First interpreter that imports sklearn and scipy; "" when none does.
inline std::string python_with_sklearn() {
  std::vector<std::string> candidates = {CSLENS_PYTHON, "/usr/bin/python3", "python3"};
  for (const auto& py : candidates) {
    if (py.empty()) continue;
    std::string cmd = "'" + py + "' -c 'import sklearn, scipy' >/dev/null 2>&1";
    if (std::system(cmd.c_str()) == 0) return py;
  }
  return "";
}

}  // namespace cslens::analysis::test
