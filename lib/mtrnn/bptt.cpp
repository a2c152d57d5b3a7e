// Forward (eq. (1)-(3)) and BPTT of the unrolled MTRNN; see bptt.hpp for the equations and shapes.
#include "mtrnn/bptt.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "mtrnn/kernels.hpp"

namespace cslens::mtrnn {
namespace {

std::string dims(long r, long c) { return "(" + std::to_string(r) + ", " + std::to_string(c) + ")"; }

template <class S>
RowVec<S> decay_of(const Architecture& arch) {  // (N) 1 - 1/tau
  RowVec<S> d(arch.N());
  for (int i = 0; i < arch.N(); ++i) d[i] = S(1.0 - 1.0 / arch.tau[i]);
  return d;
}
template <class S>
RowVec<S> inv_tau_of(const Architecture& arch) {  // (N) 1/tau
  RowVec<S> d(arch.N());
  for (int i = 0; i < arch.N(); ++i) d[i] = S(1.0 / arch.tau[i]);
  return d;
}

// The float path's (B, N) scratch blocks are std::vectors, not Eigen matrices: at least 328 bytes
// each, they start on a 64-byte boundary (lib/core/allocation.cpp), so the elementwise passes'
// 16-float loads and stores each touch one cache line; Eigen's malloc-aligned blocks split three of
// every four across two lines, and the BPTT pass ran about 1.7 times as fast aligned.
Eigen::Map<MatR<float>> rows(std::vector<float>& v, long r, long c) { return {v.data(), r, c}; }

// The given weights, or `own` made from p when none were given.
template <class S>
const Weights<S>& weights_or_own(const Architecture& arch, const ParamsView<S>& p, const Weights<S>* given,
                                 Weights<S>& own) {
  if (given) return *given;
  prepare_weights(arch, p, own);
  return own;
}

// dW (N, N) += dZ^T X over all steps and sequences: dZ, X are ((T-1)*B, N).
template <class S>
void weight_gradient_acc(const MatR<S>& dZ, const MatR<S>& X, S* dW) {
  const long N = X.cols();
  if constexpr (std::is_same_v<S, float>) {
    kernel::gemm_tn_acc(int(N), int(N), int(X.rows()), dZ.data(), N, X.data(), N, dW, N);
  } else {
    Eigen::Map<MatR<S>>(dW, N, N).noalias() += dZ.transpose() * X;
  }
}

}  // namespace

template <class S>
void prepare_weights(const Architecture& arch, const ParamsView<S>& p, Weights<S>& w) {
  w.W = p.W;  // W (masked when the architecture has a mask): the weights the network actually uses
  if (arch.masked())
    for (long k = 0; k < w.W.size(); ++k)
      if (!arch.mask[k]) w.W.data()[k] = S(0);
  if constexpr (std::is_same_v<S, float>) w.Wt = w.W.transpose();  // rows contiguous for the float kernel
}

template <class S>
LossSpec<S> LossSpec<S>::training(const MatR<S>& teacher, int T, int n_io) {
  LossSpec<S> s;
  s.target = teacher;
  s.weight = MatR<S>::Ones(T, n_io);
  s.weight.row(0).setZero();
  s.uniform = true;
  return s;
}

template <class S>
LossSpec<S> LossSpec<S>::recognition(const MatR<S>& target, int T, int n_io, int n_image) {
  if (T < 2) throw std::invalid_argument("recognition needs T >= 2 frames");
  LossSpec<S> s;
  s.target = target;
  s.weight = MatR<S>::Zero(T, n_io);
  s.weight.row(1).setOnes();                      // all IO nodes at the first predicted frame
  s.weight.row(T - 1).head(n_image).setOnes();    // image nodes only at the last frame
  return s;
}

template <class S>
void forward(const Architecture& arch, const ParamsView<S>& p, const Eigen::Ref<const MatR<S>>& cs0,
             const Eigen::Ref<const MatR<S>>& teacher, double a, int T, Trajectory<S>& out,
             const Weights<S>* weights) {
  const long N = arch.N(), IO = arch.n_io, B = cs0.rows();
  if (T < 2) throw std::invalid_argument("MTRNN forward needs T >= 2 frames, got " + std::to_string(T));
  if (!(a >= 0.0 && a <= 1.0)) throw std::invalid_argument("input mixing a must lie in [0, 1]");
  if (cs0.cols() != arch.n_cs)
    throw std::invalid_argument("Cs(0) is " + dims(cs0.rows(), cs0.cols()) + ", expected (B, " +
                                std::to_string(arch.n_cs) + ")");
  const long need_rows = a > 0.0 ? long(T) * B : B;
  if (teacher.cols() != IO || teacher.rows() < need_rows)
    throw std::invalid_argument("MTRNN teacher is " + dims(teacher.rows(), teacher.cols()) + ", expected (" +
                                std::to_string(need_rows) + ", " + std::to_string(IO) + ") = (T*B, IO)");
  Weights<S> own;
  const Weights<S>& wts = weights_or_own(arch, p, weights, own);
  const MatR<S>& W = wts.W;                     // (N, N)
  const RowVec<S> decay = decay_of<S>(arch), inv = inv_tau_of<S>(arch), b = p.b.transpose();
  const S sa = S(a), sb = S(1.0 - a);
  out.B = int(B);
  out.T = T;
  out.a = a;
  out.X.resize((T - 1) * B, N);
  out.Y.resize(T * B, N);
  out.U.setZero(B, N);
  out.U.rightCols(arch.n_cs) = cs0;             // u(0) = [0 | 0 | Cs(0)]
  out.Y.topRows(B) = out.U.array().tanh();      // y(0) = tanh(u(0))
  const MatR<S>& Wt = wts.Wt;                   // (N, N) W^T, rows contiguous for the float kernel
  constexpr bool fast = std::is_same_v<S, float>;
  MatR<S> Z(fast ? 0 : B, N);                   // (B, N) W x(s) + b (the reference path's)
  // The float path's (B, N) blocks, 64-byte aligned: each row decay and 1/tau (per element for the
  // kernel), W x(s) + b, and u(s), copied back to out.U at the end.
  std::vector<float> decay_rows, inv_rows, Zf, Uf;
  if constexpr (fast) {
    for (std::vector<float>* v : {&decay_rows, &inv_rows, &Zf, &Uf}) v->resize(size_t(B * N));
    rows(decay_rows, B, N) = decay.replicate(B, 1);
    rows(inv_rows, B, N) = inv.replicate(B, 1);
    rows(Uf, B, N) = out.U;
  }
  for (int s = 1; s < T; ++s) {
    auto xs = out.X.middleRows((s - 1) * B, B);        // (B, N) x(s)
    auto yp = out.Y.middleRows(long(s - 1) * B, B);    // (B, N) y(s-1)
    // x_ctx(s) = y_ctx(s-1), and x_io = y_io(s-1) for a start: one copy of the whole (B, N) block
    // (the float path's step s-1 wrote y(s-1) there already)
    if (!fast || s == 1) std::copy(yp.data(), yp.data() + B * N, xs.data());
    if (s == 1 || a == 1.0) {  // x_io = T(s-1)
      const long first = a == 1.0 ? (s - 1) * B : 0, pitch = teacher.outerStride();  // a Ref may be strided
      if constexpr (fast) {
        kernel::copy_rows(int(B), int(IO), teacher.data() + first * pitch, pitch, xs.data(), N);
      } else {
        for (long r = 0; r < B; ++r) {
          const S* t = teacher.data() + (first + r) * pitch;
          std::copy(t, t + IO, xs.data() + r * N);
        }
      }
    } else if (a != 0.0) {     // x_io = a T(s-1) + (1 - a) y_io(s-1)
      xs.leftCols(IO) = sa * teacher.middleRows((s - 1) * B, B) + sb * yp.leftCols(IO);
    }
    if constexpr (fast) {                              // Z = b + x W^T
      kernel::gemm_nn_set(int(B), int(N), int(N), xs.data(), N, Wt.data(), N, b.data(), Zf.data(), N, W.data(), N);
    } else {
      Z.noalias() = xs * W.transpose();                // Z = x W^T
      Z.rowwise() += b;                                //     + b
    }
    if constexpr (fast) {  // u(s) = (1 - 1/tau) u(s-1) + (1/tau) Z;  y(s) = tanh(u(s))
      kernel::leaky_tanh_forward(B * N, decay_rows.data(), inv_rows.data(), Zf.data(), Uf.data(),
                                 out.Y.data() + long(s) * B * N, s + 1 < T ? out.X.data() + long(s) * B * N : nullptr);
    } else {
      out.U.array() = out.U.array().rowwise() * decay.array() + Z.array().rowwise() * inv.array();
      out.Y.middleRows(long(s) * B, B) = out.U.array().tanh();
    }
  }
  if constexpr (fast) out.U = rows(Uf, B, N);  // u(T-1)
}

template <class S>
double loss(const Trajectory<S>& tr, const LossSpec<S>& spec, int n_io, Vec<double>* per_sequence) {
  const long B = tr.B;
  if (spec.target.rows() < long(tr.T) * B || spec.target.cols() != n_io || spec.weight.rows() != tr.T)
    throw std::invalid_argument("MTRNN loss: target " + dims(spec.target.rows(), spec.target.cols()) +
                                " / weights " + dims(spec.weight.rows(), spec.weight.cols()) +
                                " do not match the trajectory (T*B, IO) = " + dims(long(tr.T) * B, n_io));
  if (per_sequence) per_sequence->setZero(B);
  double E = 0;
  if constexpr (std::is_same_v<S, float>) {
    if (!per_sequence) {  // training: one vectorised pass per frame
      const long N = tr.Y.cols();
      for (int s = 1; s < tr.T; ++s) {
        if (!spec.uniform && spec.weight.row(s).isZero()) continue;
        E += kernel::squared_error(int(B), n_io, tr.Y.data() + long(s) * B * N, N,
                                   spec.target.data() + long(s) * B * n_io, n_io,
                                   spec.uniform ? nullptr : spec.weight.row(s).data());
      }
      return E;
    }
  }
  for (int s = 1; s < tr.T; ++s) {
    if (!spec.uniform && spec.weight.row(s).isZero()) continue;
    auto diff = (tr.y(s).leftCols(n_io) - spec.target.middleRows(long(s) * B, B)).eval();  // (B, IO)
    for (long n = 0; n < B; ++n) {
      double e = 0;
      for (int i = 0; i < n_io; ++i) e += double(spec.weight(s, i)) * double(diff(n, i)) * double(diff(n, i));
      E += e;                                  // E += sum_i w(s,i) (y_io - R)^2
      if (per_sequence) (*per_sequence)[n] += e;
    }
  }
  return E;
}

template <class S>
void backward(const Architecture& arch, const ParamsView<S>& p, const Trajectory<S>& tr,
              const LossSpec<S>& spec, S* dparams, Eigen::Ref<MatR<S>> dcs0, BackwardWorkspace<S>& ws,
              double* E_out, const Weights<S>* weights) {
  const long N = arch.N(), IO = arch.n_io, B = tr.B;
  const int T = tr.T;
  if (dcs0.rows() != B || dcs0.cols() != arch.n_cs)
    throw std::invalid_argument("dCs(0) is " + dims(dcs0.rows(), dcs0.cols()) + ", expected " + dims(B, arch.n_cs));
  if (spec.target.rows() < long(T) * B || spec.target.cols() != IO || spec.weight.rows() != T)
    throw std::invalid_argument("MTRNN backward: loss spec does not match the trajectory");
  Weights<S> own;
  const MatR<S>& W = weights_or_own(arch, p, weights, own).W;
  const RowVec<S> decay = decay_of<S>(arch), inv = inv_tau_of<S>(arch);
  const S feedback = S(1.0 - tr.a);
  ws.dZ.resize((T - 1) * B, N);
  ws.dU.setZero(B, N);  // dE/du(s+1), zero beyond the last frame
  ws.dY.setZero(B, N);  // dE/dy(s) arriving through x(s+1)
  ws.dX.resize(B, N);
  if constexpr (std::is_same_v<S, float>) {
    // The (B, N) blocks of the loop, 64-byte aligned: dX holds dE/dx(s+1) from the previous (later)
    // step, dU dE/du(s+1) (both copied to ws at the end; ws.dY is used only at s = 0). Per element:
    // the feedback weight (1 - a on the IO columns, 1 on the others), 1 - 1/tau and 1/tau; the
    // loss's targets and weights R(s) and w(s) on the IO columns, w = 0 (and R = 0) on the others.
    const size_t n = size_t(B * N);
    // dX zero: its IO columns stay zero where they are not fed back (below)
    std::vector<float> fb(n, 1.0f), dec(n), inv_t(n), R(n, 0.0f), w(n, 0.0f), dX(n, 0.0f), dU(n, 0.0f);
    rows(fb, B, N).leftCols(IO).setConstant(feedback);
    rows(dec, B, N) = decay.replicate(B, 1);
    rows(inv_t, B, N) = inv.replicate(B, 1);
    if (spec.uniform) rows(w, B, N).leftCols(IO).setOnes();
    // Frame s's targets and weights into R, w (row by row: IO floats each); whether it has
    // a loss. Each step stages the next (earlier) frame after its own BPTT pass and before its
    // product, so that the small copies' stores have reached the cache when the pass reads them.
    const auto stage = [&](int s) {
      const bool has_loss = spec.uniform || !spec.weight.row(s).isZero();
      if (has_loss) {
        kernel::copy_rows(int(B), int(IO), spec.target.data() + long(s) * B * IO, IO, R.data(), N);
        if (!spec.uniform) kernel::copy_rows(int(B), int(IO), spec.weight.row(s).data(), 0, w.data(), N);
      }
      return has_loss;
    };
    double E = 0.0;
    bool has_loss = stage(T - 1);
    for (int s = T - 1; s >= 1; --s) {
      auto dZs = ws.dZ.middleRows((s - 1) * B, B);
      kernel::bptt_step(B * N, fb.data(), dec.data(), inv_t.data(), tr.y(s).data(), has_loss ? R.data() : nullptr,
                        has_loss ? w.data() : nullptr, s == T - 1 ? nullptr : dX.data(), dU.data(), dZs.data(),
                        E_out ? &E : nullptr);
      if (s > 1) has_loss = stage(s - 1);
      // dE/dx(s) = dE/dZ(s) W; only the inputs that are fed back: the IO columns only when a < 1.
      // The columns below `first` are not written: zero from the start when a = 1 (feedback 0, so
      // never read as non-zero), and at s = 1, the last step, only the context columns are used.
      const long first = (s >= 2 && feedback != S(0)) ? 0 : IO;
      kernel::gemm_nn_set(int(B), int(N - first), int(N), dZs.data(), N, W.data() + first, N, nullptr,
                          dX.data() + first, N);
    }
    ws.dX = rows(dX, B, N);
    ws.dU = rows(dU, B, N);
    ws.dY.rightCols(N - IO) = ws.dX.rightCols(N - IO);  // x_ctx(1) = y_ctx(0); x_io(1) = T(0) is given
    ws.dY.leftCols(IO).setZero();
    if (E_out) *E_out = E;
  } else {  // the reference path (double): the same step in Eigen expressions
    if (E_out) *E_out = loss<S>(tr, spec, int(IO));
    for (int s = T - 1; s >= 1; --s) {
      auto ys = tr.y(s);  // (B, N)
      if (spec.uniform)   // dE/dy_io(s) += 2 (y_io(s) - R(s))
        ws.dY.leftCols(IO) += S(2) * (ys.leftCols(IO) - spec.target.middleRows(long(s) * B, B));
      else if (!spec.weight.row(s).isZero())  // dE/dy_io(s) += 2 w(s) (y_io(s) - R(s))
        ws.dY.leftCols(IO).array() += S(2) * ((ys.leftCols(IO) - spec.target.middleRows(long(s) * B, B)).array()
                                                .rowwise() * spec.weight.row(s).array());
      // dE/du(s) = dE/dy(s) (1 - y(s)^2) + dE/du(s+1) (1 - 1/tau);  dE/dZ(s) = dE/du(s) / tau
      auto dZs = ws.dZ.middleRows((s - 1) * B, B);
      ws.dU.array() = ws.dY.array() * (S(1) - ys.array().square()) + ws.dU.array().rowwise() * decay.array();
      dZs.array() = ws.dU.array().rowwise() * inv.array();
      ws.dX.noalias() = dZs * W;                             // dE/dx(s) = dE/dZ(s) W
      ws.dY.rightCols(N - IO) = ws.dX.rightCols(N - IO);     // x_ctx(s) = y_ctx(s-1)
      if (s >= 2 && feedback != S(0))
        ws.dY.leftCols(IO) = feedback * ws.dX.leftCols(IO);  // x_io(s) = ... + (1 - a) y_io(s-1)
      else
        ws.dY.leftCols(IO).setZero();                        // x_io(1) = T(0) is given
    }
  }
  // dE/du(0) = dE/dy(0) (1 - y(0)^2) + dE/du(1) (1 - 1/tau); Cs(0) = u_cs(0)
  auto y0 = tr.y(0);
  dcs0 += (ws.dY.rightCols(arch.n_cs).array() * (S(1) - y0.rightCols(arch.n_cs).array().square()) +
           ws.dU.rightCols(arch.n_cs).array().rowwise() * decay.tail(arch.n_cs).array()).matrix();
  if (!dparams) return;
  GradView<S> g(dparams, int(N));
  if (arch.masked()) {
    MatR<S> dW = MatR<S>::Zero(N, N);      // dE/dW = sum_s dZ(s)^T x(s), then masked
    weight_gradient_acc(ws.dZ, tr.X, dW.data());
    for (long k = 0; k < dW.size(); ++k)
      if (!arch.mask[k]) dW.data()[k] = S(0);
    g.dW += dW;
  } else {
    weight_gradient_acc(ws.dZ, tr.X, g.dW.data());  // dE/dW += sum_s dZ(s)^T x(s)
  }
  if constexpr (std::is_same_v<S, float>)       // dE/db = sum_s sum_n dZ(s)
    kernel::column_sums_acc(int(ws.dZ.rows()), int(N), ws.dZ.data(), N, g.db.data());
  else
    g.db += ws.dZ.colwise().sum().transpose();
}

#define CSLENS_MTRNN_INSTANTIATE(S)                                                                      \
  template struct LossSpec<S>;                                                                           \
  template void forward<S>(const Architecture&, const ParamsView<S>&, const Eigen::Ref<const MatR<S>>&,  \
                           const Eigen::Ref<const MatR<S>>&, double, int, Trajectory<S>&,                \
                           const Weights<S>*);                                                            \
  template void prepare_weights<S>(const Architecture&, const ParamsView<S>&, Weights<S>&);              \
  template double loss<S>(const Trajectory<S>&, const LossSpec<S>&, int, Vec<double>*);                  \
  template void backward<S>(const Architecture&, const ParamsView<S>&, const Trajectory<S>&,             \
                            const LossSpec<S>&, S*, Eigen::Ref<MatR<S>>, BackwardWorkspace<S>&, double*, \
                            const Weights<S>*);
CSLENS_MTRNN_INSTANTIATE(float)
CSLENS_MTRNN_INSTANTIATE(double)

}  // namespace cslens::mtrnn
