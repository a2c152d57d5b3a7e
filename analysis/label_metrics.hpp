// Agreement between two labelings of the same points (truth = classes, pred = clusters), with the
// definitions of scikit-learn 1.2 (sklearn.metrics.cluster), natural logarithms throughout.
//
// Dimension legend:  N = points, R = classes (truth labels), C = clusters (pred labels).
// Contingency n_rc = #points with truth r and prediction c; a_r = row sums, b_c = column sums.
//   purity       = sum_c max_r n_rc / N
//   ARI          = 2 (tp tn - fn fp) / ((tp + fn)(fn + tn) + (tp + fp)(fp + tn))  over point pairs
//                  (1 when fn = fp = 0)
//   MI           = sum n_rc/N log(N n_rc / (a_r b_c));  H(U) = -sum a_r/N log(a_r/N)
//   NMI          = MI / ((H(U) + H(V)) / 2)                       (arithmetic normalisation)
//   AMI          = (MI - E[MI]) / ((H(U) + H(V)) / 2 - E[MI])     E[MI] under the hypergeometric
//                  model of Vinh, Epps and Bailey (2010), as scikit-learn's expected_mutual_info
//   homogeneity  = MI / H(U),  completeness = MI / H(V),  V = 2 h c / (h + c)
// scikit-learn's special cases are kept: one class and one cluster give NMI = AMI = 1, a single
// cluster gives MI = 0, zero entropy gives homogeneity (or completeness) 1.
#pragma once
#include <cstdint>
#include <vector>

#include "analysis/types.hpp"

namespace cslens::analysis {

struct Contingency {
  int64_t n = 0;
  std::vector<int64_t> a;  // (R) class sizes (only classes present)
  std::vector<int64_t> b;  // (C) cluster sizes (only clusters present)
  struct Cell { int r, c; int64_t count; };
  std::vector<Cell> cells;  // non-zero n_rc, sorted by (r, c)
};

// Throws std::invalid_argument when the two labelings have different lengths.
Contingency contingency(const Labeling& truth, const Labeling& pred);

double purity(const Contingency& t);
double adjusted_rand(const Contingency& t);
double mutual_info(const Contingency& t);
double expected_mutual_info(const Contingency& t);        // fast: walks each pmf from its mode
double expected_mutual_info_naive(const Contingency& t);  // reference: every term via lgamma
double entropy_of(const std::vector<int64_t>& sizes);
double nmi(const Contingency& t);
double ami(const Contingency& t);

struct LabelScores {
  double purity, ari, nmi, ami, homogeneity, completeness, v_measure;
};
LabelScores label_scores(const Labeling& truth, const Labeling& pred);

}  // namespace cslens::analysis
