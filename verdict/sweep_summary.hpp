// A sweep's summary over seeds: how often each experiment and grid sequence satisfied the paper's
// condition (with a Wilson 95 % interval), the cluster metrics of `cslens report` per factor (mean,
// spread), the latent structure of the pull tasks, and a figure of these.
#pragma once
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cslens::verdict {

struct Interval { double lo = 0, hi = 1; };
// Wilson score interval of k successes in n trials at z (1.96: 95 %); [0, 1] when n = 0.
Interval wilson(int k, int n, double z = 1.959963984540054);

struct SeedResult {
  std::string seed;       // its folder's name, e.g. "seed-3"
  long number = 0;        // its seed, e.g. 3 (sweep.json /seed_numbers; where sweep.png places it)
  nlohmann::json verdict; // verdict.json
  nlohmann::json report;  // report.json (may be null)
};

nlohmann::json summarise(const std::vector<SeedResult>& seeds);
std::string summary_markdown(const nlohmann::json& summary);
// sweep.png: share of seeds satisfying the condition per sequence, and the pull-task structure per seed.
void summary_figure(const nlohmann::json& summary, const std::string& png);

}  // namespace cslens::verdict
