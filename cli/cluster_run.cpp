#include "cluster_run.hpp"

#include <stdexcept>

#include "analysis/kmeans.hpp"
#include "analysis/spectral.hpp"
#include "analysis/ward.hpp"
#include "points_input.hpp"

namespace cslens::cli {

std::vector<int> run_clustering(const analysis::Points& x, const ClusterArgs& a, nlohmann::json* d) {
  if (a.k < 1 || a.k > x.rows())
    throw std::invalid_argument("--k " + std::to_string(a.k) + ": must lie between 1 and the number of points (" +
                                std::to_string(x.rows()) + ")");
  if (a.method == "kmeans") {
    analysis::KMeansOptions o;
    o.k = a.k;
    o.n_init = a.n_init;
    o.seed = static_cast<uint64_t>(a.seed);
    analysis::KMeansResult r = analysis::kmeans(x, o);
    if (d) {
      (*d)["inertia"] = r.inertia;
      (*d)["n_iter"] = r.n_iter;
      (*d)["converged"] = r.converged;
      (*d)["centers"] = to_json(r.centers);
    }
    return r.labels;
  }
  if (a.method == "ward") {
    analysis::WardTree t = analysis::ward_tree(x);
    if (d) {
      nlohmann::json z = nlohmann::json::array();  // scipy linkage rows
      for (const auto& m : t.merges) z.push_back({m.a, m.b, m.height, m.size});
      (*d)["linkage"] = z;
    }
    return t.cut(a.k);
  }
  if (a.method == "spectral") {
    analysis::SpectralOptions o;
    o.k = a.k;
    o.n_neighbors = a.neighbors;
    o.n_init = a.n_init;
    o.seed = static_cast<uint64_t>(a.seed);
    o.solver = analysis::parse_eigen_solver(a.solver);
    analysis::SpectralResult r = analysis::spectral_clustering(x, o);
    if (d) {
      (*d)["eigenvalues"] = to_json(r.spectral.eigenvalues);
      (*d)["solver"] = r.spectral.solver_used == analysis::EigenSolver::Lanczos ? "lanczos" : "shift-invert";
      (*d)["matrix_ops"] = r.spectral.matrix_ops;
      (*d)["graph_components"] = r.graph_components;
      (*d)["n_neighbors"] = a.neighbors;
      (*d)["inertia"] = r.kmeans_inertia;
    }
    return r.labels;
  }
  throw std::invalid_argument("unknown --method '" + a.method + "' (use kmeans, ward or spectral)");
}

}  // namespace cslens::cli
