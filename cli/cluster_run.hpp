// One clustering call shared by `cslens cluster` and `cslens report`: k-means, Ward or spectral.
#pragma once
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::cli {

struct ClusterArgs {
  std::string method = "kmeans";
  int k = 8;
  int n_init = 10;
  long seed = 0;
  int neighbors = 10;
  std::string solver = "auto";
};

// Labels (N) and method details as JSON (inertia, centers, linkage, eigenvalues, ...).
std::vector<int> run_clustering(const analysis::Points& x, const ClusterArgs& a, nlohmann::json* details);

}  // namespace cslens::cli
