// The constant shape of an MTRNN: node groups, per-neuron time constants, optional connectivity mask.
//
// Dimension legend:  N = neurons = IO + Cf + Cs (paper's Table I: 26 + 50 + 6),
//                    IO = input-output nodes (image features first, then joints), Cf = fast context,
//                    Cs = slow context. Neurons are ordered [IO | Cf | Cs].
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace cslens::mtrnn {

struct Architecture {
  int n_io = 26, n_cf = 50, n_cs = 6;
  int n_image = 20;            // the first n_image IO nodes are image features (eq. (7) uses them)
  std::vector<double> tau;     // (N) time constant of each neuron, >= 1
  std::vector<uint8_t> mask;   // (N, N) row-major; mask[i*N+j] = 1 keeps w_ij (j -> i); empty = full

  int N() const { return n_io + n_cf + n_cs; }
  int cs_begin() const { return n_io + n_cf; }
  bool masked() const { return !mask.empty(); }

  // Groups with one time constant each; the paper's defaults are 26/50/6 with tau 1/5/40.
  static Architecture grouped(int n_io, int n_cf, int n_cs, double tau_io, double tau_cf,
                              double tau_cs, int n_image);
  static Architecture paper() { return grouped(26, 50, 6, 1.0, 5.0, 40.0, 20); }

  // Removes the direct IO <-> Cs connections (the slow context then reaches IO only through Cf, as in
  // Yamashita and Tani's MTRNN); keeps any mask already set.
  void cut_io_cs();

  // Throws std::invalid_argument naming the violated constraint.
  void validate() const;
  std::string describe() const;  // "IO 26 (tau 1) / Cf 50 (tau 5) / Cs 6 (tau 40)"
};

// Flat parameter vector layout: [ W (N*N, row-major, W(i,j) = w_ij) | b (N) ].
inline long param_count(const Architecture& a) { return long(a.N()) * a.N() + a.N(); }

}  // namespace cslens::mtrnn
