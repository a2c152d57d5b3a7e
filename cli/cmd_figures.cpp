// cslens figures: every figure of the paper (Figs. 5-9) and beyond from a run directory.
#include <cstdio>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "figures/all_figures.hpp"

namespace cslens::cli {
namespace {

struct FiguresCli {
  std::string run, out;
  figures::FigureSetOptions set;
  std::string rows;
  bool no_svg = false, all_tasks = false, json = false;
};

void run(const FiguresCli& o) {
  figures::FigureSetOptions set = o.set;
  set.svg = !o.no_svg;
  set.pull_only = !o.all_tasks;
  if (!o.rows.empty()) {
    size_t a = 0;
    while (a <= o.rows.size()) {
      size_t b = o.rows.find(',', a);
      if (b == std::string::npos) b = o.rows.size();
      if (b > a) set.rows.push_back(o.rows.substr(a, b - a));
      a = b + 1;
    }
  }
  const std::string out = o.out.empty() ? o.run + "/figures" : o.out;
  const auto res = figures::make_figures(figures::RunDir(o.run), out, set);
  int n_failed = 0;
  for (auto& r : res) n_failed += !r.failed.empty();
  if (o.json) {
    nlohmann::json j = nlohmann::json::array();
    for (auto& r : res)
      j.push_back({{"figure", r.figure}, {"files", r.files}, {"skipped", r.skipped}, {"failed", r.failed},
                   {"note", r.note}, {"seconds", r.seconds}});
    std::printf("%s\n", nlohmann::json{{"out", out}, {"figures", j}}.dump(2).c_str());
    if (n_failed) throw std::runtime_error(std::to_string(n_failed) + " figure(s) failed; the others were made");
    return;
  }
  int made = 0, failed = 0;
  double total = 0;
  for (auto& r : res) {
    total += r.seconds;
    if (!r.failed.empty()) {
      ++failed;
      std::printf("FAILED  %-22s %s\n", r.figure.c_str(), r.failed.c_str());
      continue;
    }
    if (!r.skipped.empty()) {
      std::printf("skipped %-22s %s\n", r.figure.c_str(), r.skipped.c_str());
      continue;
    }
    ++made;
    std::printf("made    %-22s %zu files, %.2f s%s%s\n", r.figure.c_str(), r.files.size(), r.seconds,
                r.note.empty() ? "" : "; ", r.note.c_str());
  }
  std::printf("%d of %zu figures in %s (%.1f s)\n", made, res.size(), out.c_str(), total);
  if (failed) throw std::runtime_error(std::to_string(failed) + " figure(s) failed (see above); the others were made");
}

}  // namespace

void add_figures(CLI::App& app) {
  auto o = std::make_shared<FiguresCli>();
  auto* c = app.add_subcommand("figures", "regenerate every figure (Figs. 5-9 and beyond) from a run directory");
  c->add_option("--run", o->run, "run directory (cslens reproduce --out DIR, or cslens simulate --out DIR)")->required();
  c->add_option("--out", o->out, "output directory (default: RUN/figures)");
  c->add_option("--steps", o->set.steps, "time steps of the image grids and overlays")->capture_default_str();
  c->add_option("--transition-steps", o->set.transition_steps, "time steps of Figs. 7 and 8")->capture_default_str();
  c->add_option("--components", o->set.components, "principal components of Fig. 9 (1-based)")->capture_default_str();
  c->add_option("--joints-experiment", o->set.joints_experiment, "experiment of Fig. 5")->capture_default_str();
  c->add_option("--fig7", o->set.fig7_experiment, "experiment of Fig. 7 (and the overlay strip)")->capture_default_str();
  c->add_option("--fig8", o->set.fig8_experiment, "experiment of Fig. 8")->capture_default_str();
  c->add_option("--rows", o->rows, "experiments of Fig. 6, in order, comma separated (default A_X,B_X,B_Y, then the rest)");
  c->add_option("--scale", o->set.scale, "nearest-neighbour upscaling of the frames in Fig. 6")->capture_default_str();
  c->add_option("--transition-width", o->set.transition_width, "width in pixels of each render in Figs. 7 and 8")
      ->capture_default_str();
  c->add_option("--altitude", o->set.altitude, "Fig. 9 3-D view: altitude in degrees (0..90)")->capture_default_str();
  c->add_option("--azimuth", o->set.azimuth, "Fig. 9 3-D view: azimuth in degrees")->capture_default_str();
  c->add_flag("--all-tasks", o->all_tasks, "Fig. 9 on all training tasks instead of the 16 pull tasks");
  c->add_flag("--no-svg", o->no_svg, "PNG only (no SVG copies of the plots)");
  c->add_flag("--json", o->json, "print what was made as JSON");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
