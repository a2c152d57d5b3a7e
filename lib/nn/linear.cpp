#include "nn/linear.hpp"

#include <stdexcept>

#include "nn/gemm.hpp"

namespace cslens::nn {

template <class Scalar>
using Mat = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
template <class Scalar>
using Vec = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;

template <class Scalar>
Linear<Scalar>::Linear(Shape3 in, int out, Precision prec) : in_(in), m_(out), prec_(prec) {
  if (in.size() <= 0 || out <= 0) throw std::invalid_argument("Linear: input and output sizes must be positive");
}

template <class Scalar>
std::vector<ParamView> Linear<Scalar>::params() const {
  return {{"weight", 0, {m_, in_.size()}}, {"bias", in_.size() * m_, {m_}}};
}

template <class Scalar>
void Linear<Scalar>::forward(const Scalar* p, const Scalar* x, int B, Scalar* y, LayerCache<Scalar>&,
                             std::vector<Scalar>& scratch) const {
  const long n = in_.size();
  const Scalar* Wt = p;                                 // [n, m]
  Eigen::Map<const Vec<Scalar>> bias(p + n * m_, m_);   // [m]
  Eigen::Map<Mat<Scalar>> Y(y, m_, B);                  // [m, B]
  // Y' [B, m] = X' Wt: the packed operand of the weight is its columns as they lie, read in place
  // (gemm_packed.cpp), 1.2 to 1.4 times as fast as packing the weight for Y = Wt' X (bench_gemm).
  // Each element is the same sum in the same order, so the same bits as Y = Wt' X.
  if (scratch.size() < size_t(long(B) * m_)) scratch.resize(size_t(long(B) * m_));
  gemm(prec_, Op::T, Op::N, B, m_, n, x, n, Wt, n, scratch.data(), B, false);
  Y = Eigen::Map<const Mat<Scalar>>(scratch.data(), B, m_).transpose();
  Y.colwise() += bias;                                  // y += b
}

template <class Scalar>
void Linear<Scalar>::backward(const Scalar* p, const Scalar* x, const Scalar* dy, int B,
                              const LayerCache<Scalar>&, Scalar* dx, Scalar* dp, std::vector<Scalar>&) const {
  const long n = in_.size();
  const Scalar* Wt = p;                           // [n, m]
  Eigen::Map<const Mat<Scalar>> dY(dy, m_, B);    // [m, B]
  Eigen::Map<Vec<Scalar>> dbias(dp + n * m_, m_); // [m]
  gemm(prec_, Op::N, Op::T, n, m_, B, x, n, dy, m_, dp, n, false);  // dL/dW' = x dy' (writes_gradient)
  dbias = dY.rowwise().sum();                                         // dL/db = sum_b dy
  if (!dx) return;
  // dL/dx = Wt dy: the weight is the product's A, whose columns (k) hold its rows contiguously, so the
  // packed kernel reads its whole groups of 32 rows in place (gemm_packed.cpp)
  gemm(prec_, Op::N, Op::N, n, B, m_, Wt, n, dy, m_, dx, n, false);
}

template class Linear<float>;
template class Linear<double>;

}  // namespace cslens::nn
