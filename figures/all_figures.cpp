#include "figures/all_figures.hpp"

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>

#include "core/text_file.hpp"
#include "figures/registry.hpp"

namespace cslens::figures {
namespace {

// OUT/README.md: what was made, from what, and what was skipped and why (reproduce checks it).
void write_index(const std::string& out_dir, const std::string& run, const std::vector<FigureOutcome>& res) {
  std::string md = "# Figures of run `" + run + "`\n\nMade by `cslens figures --run " + run + " --out " + out_dir +
                   "`. Each figure has a CSV beside it with the numbers it plots.\n";
  for (auto& r : res) {
    md += "\n## " + r.figure + "\n\n" + r.caption + "\n\n";
    if (!r.skipped.empty() || !r.failed.empty()) {
      md += (r.failed.empty() ? "Not made: " + r.skipped : "Failed: " + r.failed) + "\n";
      continue;
    }
    if (!r.note.empty()) md += "Note: " + r.note + "\n\n";
    for (auto& f : r.files) {
      const std::string name = std::filesystem::path(f).filename().string();
      if (std::filesystem::path(f).extension() == ".png") md += "![" + name + "](" + name + ")\n\n";
      else md += "- [" + name + "](" + name + ")\n";
    }
  }
  write_text_file(out_dir + "/README.md", md);
}

}  // namespace

std::vector<FigureOutcome> make_figures(const RunDir& run, const std::string& out_dir, const FigureSetOptions& o) {
  FigureJob job(run, out_dir, o);  // checks the caller's choices before anything is written
  std::filesystem::create_directories(out_dir);
  std::vector<FigureOutcome> res;
  auto run_one = [&](const FigureEntry& entry, const std::string& experiment) {
    FigureOutcome oc;
    oc.figure = entry.name + experiment;
    oc.caption = entry.caption;
    const auto t0 = std::chrono::steady_clock::now();
    try {
      oc.files = entry.make(job, experiment, oc);
    } catch (const MissingInput& e) {
      oc.skipped = e.what();
    } catch (const std::exception& e) {
      oc.failed = e.what();
      oc.files.clear();
    }
    oc.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    res.push_back(oc);
  };
  for (const FigureEntry& entry : figure_registry()) {
    if (!entry.per_experiment) {
      run_one(entry, "");
    } else if (job.predicted) {  // one per experiment with predicted frames
      for (const std::string& r : job.rows)
        if (job.predicted->index(r) >= 0) run_one(entry, r);
    }
  }
  write_index(out_dir, run.dir(), res);
  return res;
}

}  // namespace cslens::figures
