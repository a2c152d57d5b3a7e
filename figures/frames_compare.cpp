// `cslens frames`: predicted vs reference frames, their |difference| as a heatmap, RMSE per frame:
//   rmse(t) = sqrt( mean over pixels and channels of (p_t - r_t)^2 )   (intensity units, 0..255)
#include <cmath>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "figures/inputs.hpp"
#include "render/composite.hpp"
#include "render/plot.hpp"

namespace cslens::figures {
namespace {
constexpr double kHeatMax = 128;  // |difference| mapped to the top of the colour map

void check(const FrameCompareData& d) {
  const size_t fs = size_t(d.H) * d.W * 3;
  if (d.T < 1 || fs == 0 || d.predicted.size() != fs * d.T || (d.reference.size() != fs * d.T && d.reference.size() != fs))
    throw std::invalid_argument("frames: predicted must hold " + std::to_string(d.T) + " frames of " + std::to_string(d.H) +
                                " x " + std::to_string(d.W) + " x 3, the reference as many or one");
}
const uint8_t* ref_frame(const FrameCompareData& d, int t) {
  const size_t fs = size_t(d.H) * d.W * 3;
  return d.reference.size() == fs ? d.reference.data() : d.reference.data() + fs * t;
}
}  // namespace

std::vector<double> frame_rmse(const FrameCompareData& d) {
  check(d);
  const size_t fs = size_t(d.H) * d.W * 3;
  std::vector<double> out(d.T);
  for (int t = 0; t < d.T; ++t) {
    const uint8_t *p = d.predicted.data() + fs * t, *r = ref_frame(d, t);
    double s = 0;
    for (size_t i = 0; i < fs; ++i) s += (double(p[i]) - r[i]) * (double(p[i]) - r[i]);
    out[t] = std::sqrt(s / fs);
  }
  return out;
}

std::vector<std::string> frames_compare(const FrameCompareData& d, const Output& out, const std::string& stem) {
  const std::vector<double> rmse = frame_rmse(d);
  check_steps(d.steps, d.T);
  if (d.scale < 1 || d.scale > 32) throw std::invalid_argument("frames: scale must lie in 1..32");
  const size_t fs = size_t(d.H) * d.W * 3;
  render::GridRow rp{d.predicted_label, {}}, rr{d.reference_label, {}}, rd{"|difference|", {}};
  std::vector<std::string> titles;
  for (const int& t : d.steps) {
    const uint8_t *p = d.predicted.data() + fs * t, *r = ref_frame(d, t);
    rp.cells.push_back({render::to_bgr(p, d.W, d.H, d.scale), true, render::kPredictedRed, ""});
    // One reference frame (a goal) is drawn once, under the last step; every heatmap compares with it.
    const bool single = d.reference.size() == fs, last = (&t == &d.steps.back());
    if (!single || last)
      rr.cells.push_back({render::to_bgr(r, d.W, d.H, d.scale), true, render::kGivenBlue,
                          single ? "compared with every step" : ""});
    else
      rr.cells.push_back({cv::Mat(), false, render::kInk, ""});
    cv::Mat diff(d.H, d.W, CV_8UC1);
    for (int i = 0; i < d.H * d.W; ++i) {
      const double m = (std::abs(p[3 * i] - r[3 * i]) + std::abs(p[3 * i + 1] - r[3 * i + 1]) + std::abs(p[3 * i + 2] - r[3 * i + 2])) / 3.0;
      diff.data[i] = uint8_t(std::min(255.0, 255.0 * m / kHeatMax));
    }
    cv::Mat heat;
    cv::applyColorMap(diff, heat, cv::COLORMAP_INFERNO);
    cv::resize(heat, heat, cv::Size(d.W * d.scale, d.H * d.scale), 0, 0, cv::INTER_NEAREST);
    char cap[64];
    std::snprintf(cap, sizeof cap, "RMSE %.1f", rmse[t]);
    rd.cells.push_back({heat, false, render::kInk, cap});
    titles.push_back("t = " + std::to_string(t));
  }
  render::GridStyle st;
  st.title = d.title;
  st.text_px = std::max(14.0, 5.0 * d.scale);
  st.column_titles = titles;
  st.footnotes = {"Red: " + d.predicted_label + ". Blue: " + d.reference_label + ".",
                  "Heatmap: mean |difference| over the 3 channels, black 0 to yellow >= " + num(kHeatMax) +
                      " (inferno); RMSE in intensity units 0..255."};
  cv::Mat img = render::frame_grid({rp, rr, rd}, st);

  render::Panel pn;
  pn.xlabel = "time step";
  pn.ylabel = "RMSE (intensity, 0-255)";
  const double span = std::max(1, d.T - 1);
  pn.x = {-0.02 * span, 1.02 * span};  // room for the markers at the ends
  render::Series all, shown;
  for (int t = 0; t < d.T; ++t) all.x.push_back(t), all.y.push_back(rmse[t]);
  all.colour = render::kPredictedRed, all.label = "RMSE per frame";
  for (int t : d.steps) shown.x.push_back(t), shown.y.push_back(rmse[t]);
  shown.colour = render::kInk, shown.line = render::LineStyle::None, shown.marker = "●", shown.label = "frames shown";
  pn.series = {all, shown};
  double hi = 0;
  for (double v : rmse) hi = std::max(hi, v);
  pn.y = {0, std::max(1.0, hi * 1.1)};
  render::Figure f;
  f.width = 1000, f.height = 480;
  f.title = d.title.empty() ? "" : d.title + ": error per frame";
  f.panels = {pn};

  Csv csv({"t", "rmse", "shown"});
  for (int t = 0; t < d.T; ++t) {
    bool s = false;
    for (int u : d.steps) s |= (u == t);
    csv.row({num(t), num(rmse[t]), s ? "1" : "0"});
  }
  std::vector<std::string> files{out.path(stem, ".png"), out.path(stem + "_error", ".png"), out.path(stem, ".csv")};
  render::write_png(files[0], img);
  render::draw(f, files[1]);
  if (out.svg) render::draw(f, out.path(stem + "_error", ".svg")), files.push_back(out.path(stem + "_error", ".svg"));
  csv.write(files[2]);
  return files;
}

// From a run (registry.hpp): an experiment's predicted frames against its trained task's.
std::vector<std::string> make_frames_compare(FigureJob& job, const std::string& r, FigureOutcome&) {
  const Dataset& world = job.world;
  const int b = job.predicted->index(r);
  const int n = target_sequence(world, expected_for(job.eval, r), job.config);
  FrameCompareData d;
  d.T = world.T, d.H = world.H, d.W = world.W, d.steps = job.steps;
  d.predicted.assign(job.predicted->frame(b, 0), job.predicted->frame(b, 0) + world.frame_size() * world.T);
  d.reference.assign(world.frame(n, 0), world.frame(n, 0) + world.frame_size() * world.T);
  d.predicted_label = "predicted (" + r + ")", d.reference_label = "trained: " + world.labels.name[n];
  d.title = "Experiment " + r + ": predicted vs trained frames";
  return frames_compare(d, job.out, "frames_" + r);
}

}  // namespace cslens::figures
