#include "analysis/placement.hpp"

#include <limits>
#include <stdexcept>

#include "analysis/knn.hpp"

namespace cslens::analysis {

PlacementResult place(const Points& trained, const Points& rec, const Labeling& clusters,
                      const std::vector<NamedLabeling>& factors, const PlaceOptions& opt) {
  if (trained.cols() != rec.cols())
    throw std::invalid_argument("placement: trained points have " + std::to_string(trained.cols()) +
                                " dimensions, recognised points " + std::to_string(rec.cols()));
  PlacementResult out;
  out.spread = fit_spread(trained, clusters, opt.level);
  Neighbours nb = knn(trained, rec, opt.k_nearest);
  out.points.resize(rec.rows());
  for (Eigen::Index m = 0; m < rec.rows(); ++m) {
    Placed& p = out.points[m];
    p.nearest.assign(nb.index.begin() + m * nb.k, nb.index.begin() + (m + 1) * nb.k);
    p.nearest_dist.assign(nb.dist.begin() + m * nb.k, nb.dist.begin() + (m + 1) * nb.k);
    double best = std::numeric_limits<double>::infinity();
    for (size_t c = 0; c < out.spread.clusters.size(); ++c) {
      double d = (rec.row(m) - out.spread.clusters[c].centroid).norm();
      if (d < best) best = d, p.cluster = static_cast<int>(c);
    }
    p.centroid_distance = best;
    p.mahalanobis = out.spread.mahalanobis(rec.row(m), p.cluster);
    p.inside = p.mahalanobis * p.mahalanobis <= out.spread.threshold;
  }
  for (const auto& [name, y] : factors) {
    HarmonicResult h = harmonic_propagation(trained, y, rec, opt.harmonic);
    out.harmonic_sigma = h.sigma;
    for (Eigen::Index m = 0; m < rec.rows(); ++m) {
      FactorDistribution f;
      f.factor = name;
      f.labels = y.names;
      f.reached = h.reached[m] != 0;
      f.p.resize(y.k());
      int arg = 0;
      for (int k = 0; k < y.k(); ++k) {
        f.p[k] = h.distribution(m, k);
        if (f.p[k] > f.p[arg]) arg = k;
      }
      f.most_likely = y.k() > 0 ? y.names[arg] : "";
      out.points[m].factors.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace cslens::analysis
