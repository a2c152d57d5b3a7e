// Closed-loop generation: from (IO(0), Cs(0)) the network feeds its own IO outputs back (a = 0).
//
// Dimension legend:  B = sequences, T = frames, IO / Cs = group sizes.
#pragma once
#include "mtrnn/bptt.hpp"

namespace cslens::mtrnn {

// Returns (T*B, IO) step-major: frame 0 is io0 itself, frame s >= 1 is y_io(s).
template <class S>
MatR<S> generate(const Architecture& arch, const ParamsView<S>& p, const Eigen::Ref<const MatR<S>>& cs0,
                 const Eigen::Ref<const MatR<S>>& io0, int T) {
  if (io0.rows() != cs0.rows())
    throw std::invalid_argument("generate: IO(0) has " + std::to_string(io0.rows()) + " rows, Cs(0) " +
                                std::to_string(cs0.rows()));
  Trajectory<S> tr;
  forward<S>(arch, p, cs0, io0, 0.0, T, tr);
  MatR<S> out(long(T) * io0.rows(), arch.n_io);
  out.topRows(io0.rows()) = io0;
  out.bottomRows(long(T - 1) * io0.rows()) = tr.Y.bottomRows(long(T - 1) * io0.rows()).leftCols(arch.n_io);
  return out;
}

}  // namespace cslens::mtrnn
