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
  nlohmann::json verdict; // verdict.json
  nlohmann::json report;  // report.json (may be null)
};

nlohmann::json summarise(const std::vector<SeedResult>& seeds);
std::string summary_markdown(const nlohmann::json& summary);
// sweep.png: share of seeds satisfying the condition per sequence, and the pull-task structure per seed.
void summary_figure(const nlohmann::json& summary, const std::string& png);
// The seeds' numbers from their folders' names ("seed-3" -> 3), as sweep.png places them (a
// --seed-list 3,4,5 sweep at 3, 4 and 5); empty when a name has no number after its last '-'.
std::vector<long> seed_numbers(const std::vector<std::string>& folder_names);

}  // namespace cslens::verdict
