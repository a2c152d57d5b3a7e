// Points and labelings: the two inputs every analysis routine takes.
//
// Dimension legend:  N = points, D = dimensions of the latent space (Cs), K = distinct labels.
// Points are row-major (one point per row), as numpy, HDF5 and CSV files hold them.
// A Labeling maps each point to an integer code 0..K-1; `names` holds the code's label text,
// sorted as numpy.unique sorts, so that codes are reproducible from the strings alone.
#pragma once
#include <Eigen/Dense>

#include <string>
#include <vector>

namespace cslens::analysis {

using Points = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;  // (N, D)

struct Labeling {
  std::vector<int> codes;          // (N) in 0..K-1
  std::vector<std::string> names;  // (K) label text of each code, sorted
  int n() const { return static_cast<int>(codes.size()); }
  int k() const { return static_cast<int>(names.size()); }
  std::vector<int> counts() const;  // (K) points per code
};

// Sorted unique label texts become codes 0..K-1.
Labeling encode_labels(const std::vector<std::string>& text);
// Integer assignments (e.g. cluster ids, any values) become codes; names are the decimal ids.
Labeling encode_ids(const std::vector<int>& ids);

// Throws std::invalid_argument("<what>: non-finite value nan at row r, column c") (0-based).
void check_finite(const Points& x, const std::string& what);
// Throws std::invalid_argument("<what>: 36 points but 35 labels") when the counts differ.
void check_count(const Points& x, const Labeling& y, const std::string& what);

}  // namespace cslens::analysis
