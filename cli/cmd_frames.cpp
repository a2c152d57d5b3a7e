// cslens frames: predicted and reference frames side by side, |difference| heatmaps, RMSE per frame.
#include <cstdio>
#include <filesystem>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "figures/figures.hpp"
#include "figures/inputs.hpp"

namespace cslens::cli {
namespace {

struct FramesCli {
  std::string predicted, reference, out, steps = "0,20,40,60,80,100,120,143", title;
  int scale = 4;
  bool no_svg = false, json = false;
};

void run(const FramesCli& o) {
  const figures::FrameSequence p = figures::load_frames(o.predicted), r = figures::load_frames(o.reference);
  if (p.H != r.H || p.W != r.W)
    throw std::invalid_argument("frames: predicted frames are " + std::to_string(p.W) + "x" + std::to_string(p.H) +
                                ", the reference " + std::to_string(r.W) + "x" + std::to_string(r.H));
  if (r.T != 1 && r.T != p.T)
    throw std::invalid_argument("frames: predicted has " + std::to_string(p.T) + " frames, the reference " +
                                std::to_string(r.T) + " (give as many, or one, e.g. FILE.h5:goal:A_X)");
  const std::filesystem::path out(o.out);
  if (out.extension() != ".png") throw std::invalid_argument("frames: --out must name a .png file, not " + o.out);
  figures::FrameCompareData d;
  d.T = p.T, d.H = p.H, d.W = p.W, d.scale = o.scale;
  d.predicted = p.frames, d.reference = r.frames;
  d.steps = figures::parse_steps(o.steps, p.T);
  d.predicted_label = p.label, d.reference_label = r.label;
  d.title = o.title;
  const std::string dir = out.parent_path().empty() ? "." : out.parent_path().string();
  std::filesystem::create_directories(dir);
  const auto files = figures::frames_compare(d, figures::Output{dir, !o.no_svg}, out.stem().string());
  const auto rmse = figures::frame_rmse(d);
  if (o.json) {
    nlohmann::json j{{"files", files}, {"predicted", p.label}, {"reference", r.label}, {"rmse", rmse}};
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  double mean = 0;
  for (double v : rmse) mean += v / rmse.size();
  std::printf("%s vs %s: mean RMSE %.2f (intensity 0-255), last frame %.2f\n", p.label.c_str(), r.label.c_str(), mean,
              rmse.back());
  for (auto& f : files) std::printf("wrote %s\n", f.c_str());
}

}  // namespace

void add_frames(CLI::App& app) {
  auto o = std::make_shared<FramesCli>();
  auto* c = app.add_subcommand("frames", "predicted vs reference frames with difference heatmaps and RMSE per frame");
  c->add_option("--predicted", o->predicted, "FILE.h5:KEY (generated.h5:A_X, world.h5:3, eval.h5:A_X)")->required();
  c->add_option("--reference", o->reference, "FILE.h5:KEY, or FILE.h5:goal:NAME for one goal frame")->required();
  c->add_option("--out", o->out, "PNG to write (CSV and the error plot beside it)")->required();
  c->add_option("--steps", o->steps, "time steps shown")->capture_default_str();
  c->add_option("--scale", o->scale, "nearest-neighbour upscaling")->capture_default_str();
  c->add_option("--title", o->title, "figure title");
  c->add_flag("--no-svg", o->no_svg, "PNG only");
  c->add_flag("--json", o->json, "print the files and the RMSE per frame as JSON");
  c->callback([o] { run(*o); });
}

}  // namespace cslens::cli
