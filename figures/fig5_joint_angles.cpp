// Fig. 5: joint angles through time, rescaled per joint to [-1, 1] with the training set's range:
//   s = -1 + 2 (q - lo_d) / (hi_d - lo_d)      (hi_d == lo_d -> s = 0)
#include <algorithm>
#include <stdexcept>

#include "figures/csv.hpp"
#include "figures/palette.hpp"
#include "figures/figures.hpp"
#include "figures/registry.hpp"
#include "render/plot.hpp"

namespace cslens::figures {

std::vector<std::string> fig5_joint_angles(const JointAnglesData& d, const Output& out, const std::string& stem) {
  const size_t n = size_t(d.T) * d.D;
  if (d.T < 2 || d.D < 1 || d.trained.size() != n || (!d.generated.empty() && d.generated.size() != n) ||
      d.lo.size() != size_t(d.D) || d.hi.size() != size_t(d.D))
    throw std::invalid_argument("fig5: expected trained (and generated) joints of " + std::to_string(d.T) + " x " +
                                std::to_string(d.D) + " and per-joint bounds of " + std::to_string(d.D));
  auto rescale = [&](float q, int j) {
    const double r = double(d.hi[j]) - d.lo[j];
    return r > 0 ? -1.0 + 2.0 * (q - d.lo[j]) / r : 0.0;
  };
  render::Panel p;
  p.xlabel = "time step (" + num(d.dt) + " s each)";
  p.ylabel = "joint angle, rescaled";
  p.x = {0, double(d.T - 1)};
  double ylo = -1.0, yhi = 1.0;  // at least [-1, 1]; wider when a generated motion leaves it
  std::vector<std::string> header{"t"};
  for (int j = 0; j < d.D; ++j) header.push_back("trained_j" + std::to_string(j + 1));
  if (!d.generated.empty())
    for (int j = 0; j < d.D; ++j) header.push_back("generated_j" + std::to_string(j + 1));
  Csv csv(header);
  std::vector<std::vector<double>> tr(d.D), ge(d.D);
  for (int t = 0; t < d.T; ++t) {
    std::vector<std::string> row{num(t)};
    for (int j = 0; j < d.D; ++j) tr[j].push_back(rescale(d.trained[size_t(t) * d.D + j], j)), row.push_back(num(tr[j].back()));
    if (!d.generated.empty())
      for (int j = 0; j < d.D; ++j)
        ge[j].push_back(rescale(d.generated[size_t(t) * d.D + j], j)), row.push_back(num(ge[j].back()));
    csv.row(row);
  }
  for (auto* v : {&tr, &ge})
    for (auto& js : *v)
      for (double y : js) ylo = std::min(ylo, y), yhi = std::max(yhi, y);
  p.y = {ylo - 0.08 * (yhi - ylo), yhi + 0.08 * (yhi - ylo)};
  std::vector<double> ts(d.T);
  for (int t = 0; t < d.T; ++t) ts[t] = t;
  for (int j = 0; j < d.D; ++j) {
    render::Series s;
    s.x = ts, s.y = tr[j], s.colour = figures::joint_colour(j), s.line = render::LineStyle::Dotted, s.line_width = 2.2;
    s.label = "joint " + std::to_string(j + 1);
    if (!d.generated.empty()) {
      render::Series g = s;
      g.y = ge[j], g.line = render::LineStyle::Solid, g.line_width = 2.0;
      p.series.push_back(g);  // the solid line carries the joint's legend entry
      s.label.clear();
    }
    p.series.push_back(s);
  }
  // Style key in black: which line is which source.
  render::Series key;
  key.colour = render::kInk;
  key.line = render::LineStyle::Dotted, key.label = d.trained_label + " (dotted)";
  p.series.push_back(key);
  if (!d.generated.empty()) key.line = render::LineStyle::Solid, key.label = d.generated_label + " (solid)", p.series.push_back(key);

  render::Figure f;
  f.width = 1100, f.height = 620;
  f.title = d.title;
  f.panels = {p};
  std::vector<std::string> files{out.path(stem, ".png"), out.path(stem, ".csv")};
  render::draw(f, files[0]);
  if (out.svg) render::draw(f, out.path(stem, ".svg")), files.push_back(out.path(stem, ".svg"));
  csv.write(files[1]);
  return files;
}

// From a run (registry.hpp): the trained task the experiment should recall, and its generated motion.
std::vector<std::string> make_fig5_joint_angles(FigureJob& job, const std::string&, FigureOutcome& oc) {
  const Dataset& world = job.world;
  const std::string& exp = job.joints_experiment;
  const int n = target_sequence(world, expected_for(job.eval, exp), job.config);
  JointAnglesData d;
  d.T = world.T, d.D = world.D, d.dt = world.dt, d.lo = job.joint_lo, d.hi = job.joint_hi;
  d.trained.assign(world.joint(n, 0), world.joint(n, 0) + size_t(world.T) * world.D);
  d.title = "Joint angles, experiment " + exp + " (trained: " + world.labels.name[n] + ")";
  const GeneratedJoints* gen = job.generated;
  const int g = gen ? gen->index(exp) : -1;
  if (g >= 0 && gen->T == world.T && gen->D == world.D) {
    d.generated.assign(gen->of(g), gen->of(g) + size_t(gen->T) * gen->D);
    d.generated_label = "generated";
  } else {
    oc.note = "trained data only: " + (gen ? "no generated motion of " + exp : job.data.missing_generated());
  }
  return fig5_joint_angles(d, job.out);
}

}  // namespace cslens::figures
