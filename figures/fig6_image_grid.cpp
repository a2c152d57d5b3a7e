// Fig. 6: the given initial and goal frames in blue borders, the frames between (predicted by the
// model, red; or recorded, grey) at chosen steps, one row per experiment.
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "figures/csv.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "figures/inputs.hpp"
#include "render/composite.hpp"

namespace cslens::figures {
namespace {
double mean_of(const uint8_t* p, size_t n) {
  double s = 0;
  for (size_t i = 0; i < n; ++i) s += p[i];
  return n ? s / n : 0;
}
}  // namespace

cv::Mat image_grid(const ImageGridData& d, render::GridGeometry* geo) {
  const size_t fs = size_t(d.H) * d.W * 3;
  if (d.rows.empty()) throw std::invalid_argument("fig6: no rows");
  if (d.scale < 1 || d.scale > 32) throw std::invalid_argument("fig6: scale must lie in 1..32");
  check_steps(d.steps, d.T);
  std::vector<render::GridRow> rows;
  for (auto& r : d.rows) {
    if (r.initial.size() != fs || r.goal.size() != fs || r.frames.size() != fs * d.T)
      throw std::invalid_argument("fig6: row '" + r.label + "' needs an initial and a goal frame of " + std::to_string(d.H) +
                                  " x " + std::to_string(d.W) + " x 3 and " + std::to_string(d.T) + " frames");
    render::GridRow g;
    g.label = r.label;
    g.cells.push_back({render::to_bgr(r.initial.data(), d.W, d.H, d.scale), true, render::kGivenBlue, ""});
    for (int s : d.steps)
      g.cells.push_back({render::to_bgr(r.frames.data() + fs * s, d.W, d.H, d.scale), true, r.frames_border, ""});
    g.cells.push_back({render::to_bgr(r.goal.data(), d.W, d.H, d.scale), true, render::kGivenBlue, ""});
    rows.push_back(std::move(g));
  }
  render::GridStyle st;
  st.title = d.title;
  st.text_px = std::max(14.0, 6.0 * d.scale);
  st.column_titles.push_back("initial, t = 0");
  for (int s : d.steps) st.column_titles.push_back("t = " + std::to_string(s));
  st.column_titles.push_back("goal");
  const bool red = d.rows[0].frames_border == render::kPredictedRed;
  st.footnotes.push_back("Blue border: given frames (initial state and goal image). " + std::string(red ? "Red" : "Grey") +
                         " border: " + d.frames_word + " frames at the time steps shown (0.1 s per step).");
  return render::frame_grid(rows, st, geo);
}

std::vector<std::string> fig6_image_grid(const ImageGridData& d, const Output& out, const std::string& stem) {
  cv::Mat img = image_grid(d);
  const size_t fs = size_t(d.H) * d.W * 3;
  Csv csv({"row", "column", "t", "border", "mean_intensity"});
  for (auto& r : d.rows) {
    csv.row({r.label, "initial", "0", "blue", num(mean_of(r.initial.data(), fs))});
    for (int s : d.steps)
      csv.row({r.label, d.frames_word, num(s), r.frames_border == render::kPredictedRed ? "red" : "grey",
               num(mean_of(r.frames.data() + fs * s, fs))});
    csv.row({r.label, "goal", "", "blue", num(mean_of(r.goal.data(), fs))});
  }
  std::vector<std::string> files{out.path(stem, ".png"), out.path(stem, ".csv")};
  render::write_png(files[0], img);
  csv.write(files[1]);
  return files;
}

// From a run (registry.hpp).
std::vector<std::string> make_fig6_image_grid(FigureJob& job, const std::string&, FigureOutcome&) {
  if (!job.predicted_mismatch.empty()) throw std::runtime_error(job.predicted_mismatch);
  if (!job.predicted) throw MissingInput(job.data.missing_predicted());
  ImageGridData d = job.grid_rows(true);
  d.title = "Given (blue) and predicted (red) images";
  if (d.rows.empty()) throw MissingInput(job.run.path("generated.h5") + " has none of the experiments " + job.rows[0] + "...");
  return fig6_image_grid(d, job.out);
}

std::vector<std::string> make_fig6_target_grid(FigureJob& job, const std::string&, FigureOutcome&) {
  ImageGridData d = job.grid_rows(false);
  d.frames_word = "trained";
  d.title = "Given frames (blue) and the trained task each experiment should recall (grey)";
  return fig6_image_grid(d, job.out, "fig6_target_grid");
}

}  // namespace cslens::figures
