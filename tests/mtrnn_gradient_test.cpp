// Finite-difference checks of the unrolled MTRNN's gradients (W, b, Cs(0)) in open loop, closed
// loop, mixed input and the recognition error of eq. (7); the float kernel against the double one;
// the connectivity mask. Odd, non-square group sizes and fixed seeds throughout.
#include <gtest/gtest.h>

#include <random>

#include "core/gradcheck.hpp"
#include "mtrnn/bptt.hpp"
#include "mtrnn/generation.hpp"
#include "mtrnn/kernels.hpp"

using namespace cslens;
using namespace cslens::mtrnn;

namespace {

struct Problem {
  Architecture arch = Architecture::grouped(3, 4, 2, 1.0, 3.0, 7.0, 2);
  int B = 2, T = 7;
  MatR<double> teacher;  // (T*B, IO)
  Eigen::VectorXd theta; // [W | b | Cs(0)]
  explicit Problem(unsigned seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> n(0.0, 1.0);
    teacher = MatR<double>(long(T) * B, arch.n_io);
    for (long k = 0; k < teacher.size(); ++k) teacher.data()[k] = 0.7 * std::tanh(n(rng));
    theta.resize(param_count(arch) + long(B) * arch.n_cs);
    for (long k = 0; k < theta.size(); ++k) theta[k] = 0.6 * n(rng);
  }
  long P() const { return param_count(arch); }
};

// E(theta) and its analytic gradient for mixing a and the given loss spec.
double run(const Problem& pr, const Eigen::VectorXd& theta, double a, const LossSpec<double>& spec,
           Eigen::VectorXd* grad) {
  ParamsView<double> p(theta.data(), pr.arch.N());
  Eigen::Map<const MatR<double>> cs0(theta.data() + pr.P(), pr.B, pr.arch.n_cs);
  Trajectory<double> tr;
  forward<double>(pr.arch, p, cs0, pr.teacher, a, pr.T, tr);
  const double E = loss<double>(tr, spec, pr.arch.n_io);
  if (grad) {
    grad->setZero(theta.size());
    Eigen::Map<MatR<double>> dcs0(grad->data() + pr.P(), pr.B, pr.arch.n_cs);
    BackwardWorkspace<double> ws;
    backward<double>(pr.arch, p, tr, spec, grad->data(), dcs0, ws);
  }
  return E;
}

void expect_gradient_ok(const Problem& pr, double a, const LossSpec<double>& spec) {
  Eigen::VectorXd g;
  run(pr, pr.theta, a, spec, &g);
  auto f = [&](const Eigen::VectorXd& x) { return run(pr, x, a, spec, nullptr); };
  GradCheckResult r = check_gradient(f, pr.theta, g, 1e-6, 100000);
  EXPECT_EQ(r.checked, pr.theta.size());
  EXPECT_LT(r.max_rel_error, 1e-6) << "a = " << a << ", worst coordinate " << r.worst << " analytic "
                                   << r.analytic << " numeric " << r.numeric;
  // Cs(0) gradients on their own, so a tiny W error cannot hide a wrong dCs(0).
  Eigen::VectorXd cs_only = pr.theta;
  double worst = 0;
  for (long k = pr.P(); k < pr.theta.size(); ++k) {
    const double h = 1e-6, x = cs_only[k];
    cs_only[k] = x + h;
    const double fp = f(cs_only);
    cs_only[k] = x - h;
    const double fm = f(cs_only);
    cs_only[k] = x;
    worst = std::max(worst, std::abs((fp - fm) / (2 * h) - g[k]) / std::max(1.0, std::abs(g[k])));
    EXPECT_NE(g[k], 0.0) << "Cs(0) gradient vanished at coordinate " << k;
  }
  EXPECT_LT(worst, 1e-6) << "Cs(0) gradient, a = " << a;
}

}  // namespace

TEST(MtrnnGradient, OpenLoop) {
  Problem pr(1);
  expect_gradient_ok(pr, 1.0, LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io));
}

TEST(MtrnnGradient, ClosedLoop) {
  Problem pr(2);
  expect_gradient_ok(pr, 0.0, LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io));
}

TEST(MtrnnGradient, MixedInput) {
  Problem pr(3);
  expect_gradient_ok(pr, 0.37, LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io));
}

TEST(MtrnnGradient, RecognitionErrorEq7) {
  Problem pr(4);
  LossSpec<double> spec = LossSpec<double>::recognition(pr.teacher, pr.T, pr.arch.n_io, pr.arch.n_image);
  // Only frame 1 (all IO) and frame T-1 (image nodes) count.
  EXPECT_EQ(spec.weight.sum(), pr.arch.n_io + pr.arch.n_image);
  EXPECT_EQ(spec.weight(pr.T - 1, pr.arch.n_io - 1), 0.0);
  expect_gradient_ok(pr, 0.0, spec);
}

TEST(MtrnnGradient, FeedbackPathMatters) {
  // Closed-loop and open-loop gradients differ: the feedback path carries gradient.
  Problem pr(5);
  auto spec = LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io);
  Eigen::VectorXd g0, g1;
  run(pr, pr.theta, 0.0, spec, &g0);
  run(pr, pr.theta, 1.0, spec, &g1);
  EXPECT_GT((g0 - g1).norm(), 1e-3 * g1.norm());
}

TEST(MtrnnGradient, MaskZeroesGradientAndWeights) {
  Problem pr(6);
  const int N = pr.arch.N();
  pr.arch.mask.assign(size_t(N) * N, 1);
  for (int i = 0; i < N; ++i) pr.arch.mask[size_t(i) * N + (i * 5 + 2) % N] = 0;  // cut one link per row
  auto spec = LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io);
  expect_gradient_ok(pr, 0.5, spec);
  Eigen::VectorXd g;
  run(pr, pr.theta, 0.5, spec, &g);
  for (int i = 0; i < N; ++i) EXPECT_EQ(g[long(i) * N + (i * 5 + 2) % N], 0.0);
  // A masked weight has no effect on the forward pass.
  Eigen::VectorXd t2 = pr.theta;
  t2[2] += 10.0;  // (0, 2) is masked
  EXPECT_EQ(run(pr, t2, 0.5, spec, nullptr), run(pr, pr.theta, 0.5, spec, nullptr));
}

TEST(MtrnnGradient, FloatKernelMatchesDouble) {
  Problem pr(7);
  auto spec_d = LossSpec<double>::training(pr.teacher, pr.T, pr.arch.n_io);
  Eigen::VectorXd gd;
  const double Ed = run(pr, pr.theta, 0.3, spec_d, &gd);
  Vec<float> theta_f = pr.theta.cast<float>();
  MatR<float> teacher_f = pr.teacher.cast<float>();
  ParamsView<float> p(theta_f.data(), pr.arch.N());
  Eigen::Map<const MatR<float>> cs0(theta_f.data() + pr.P(), pr.B, pr.arch.n_cs);
  Trajectory<float> tr;
  forward<float>(pr.arch, p, cs0, teacher_f, 0.3, pr.T, tr);
  auto spec_f = LossSpec<float>::training(teacher_f, pr.T, pr.arch.n_io);
  EXPECT_NEAR(loss<float>(tr, spec_f, pr.arch.n_io), Ed, 1e-4 * std::max(1.0, Ed));
  Vec<float> gf = Vec<float>::Zero(theta_f.size());
  Eigen::Map<MatR<float>> dcs0(gf.data() + pr.P(), pr.B, pr.arch.n_cs);
  BackwardWorkspace<float> ws;
  backward<float>(pr.arch, p, tr, spec_f, gf.data(), dcs0, ws);
  EXPECT_LT((gf.cast<double>() - gd).norm(), 1e-4 * std::max(1.0, gd.norm()));
}

// Weights made once (prepare_weights, as the trainer and recognition share them) give the same bits
// as each call making its own, masked or not.
TEST(MtrnnGradient, PreparedWeightsGiveTheSameBits) {
  for (bool masked : {false, true}) {
    Problem pr(9);
    if (masked) {
      pr.arch.mask.assign(size_t(pr.arch.N()) * pr.arch.N(), 1);
      for (int i = 0; i < pr.arch.N(); ++i) pr.arch.mask[size_t(i) * pr.arch.N() + (i * 5 + 2) % pr.arch.N()] = 0;
    }
    Vec<float> theta_f = pr.theta.cast<float>();
    MatR<float> teacher_f = pr.teacher.cast<float>();
    ParamsView<float> p(theta_f.data(), pr.arch.N());
    Eigen::Map<const MatR<float>> cs0(theta_f.data() + pr.P(), pr.B, pr.arch.n_cs);
    Weights<float> w;
    prepare_weights(pr.arch, p, w);
    const auto spec = LossSpec<float>::training(teacher_f, pr.T, pr.arch.n_io);
    Trajectory<float> t_own, t_given;
    forward<float>(pr.arch, p, cs0, teacher_f, 0.3, pr.T, t_own);
    forward<float>(pr.arch, p, cs0, teacher_f, 0.3, pr.T, t_given, &w);
    EXPECT_EQ(t_own.Y, t_given.Y) << "masked " << masked;
    Vec<float> g_own = Vec<float>::Zero(theta_f.size()), g_given = g_own;
    Eigen::Map<MatR<float>> d_own(g_own.data() + pr.P(), pr.B, pr.arch.n_cs), d_given(g_given.data() + pr.P(), pr.B, pr.arch.n_cs);
    BackwardWorkspace<float> ws;
    double e_own = 0, e_given = 0;
    backward<float>(pr.arch, p, t_own, spec, g_own.data(), d_own, ws, &e_own);
    backward<float>(pr.arch, p, t_given, spec, g_given.data(), d_given, ws, &e_given, &w);
    EXPECT_EQ(g_own, g_given) << "masked " << masked;
    EXPECT_EQ(e_own, e_given);
    // The given weights are the ones used: weights of another parameter vector give another run.
    Vec<float> other = theta_f;
    other.head(long(pr.arch.N()) * pr.arch.N()) *= 1.5f;
    Weights<float> w_other;
    prepare_weights(pr.arch, ParamsView<float>(other.data(), pr.arch.N()), w_other);
    Trajectory<float> t_other;
    forward<float>(pr.arch, p, cs0, teacher_f, 0.3, pr.T, t_other, &w_other);
    EXPECT_NE(t_other.Y, t_own.Y) << "masked " << masked;
    Vec<float> g_other = Vec<float>::Zero(theta_f.size());
    Eigen::Map<MatR<float>> d_other(g_other.data() + pr.P(), pr.B, pr.arch.n_cs);
    backward<float>(pr.arch, p, t_own, spec, g_other.data(), d_other, ws, nullptr, &w_other);
    EXPECT_NE(g_other, g_own) << "masked " << masked;
  }
}

TEST(MtrnnGradient, GenerationIsClosedLoopForward) {
  Problem pr(8);
  ParamsView<double> p(pr.theta.data(), pr.arch.N());
  Eigen::Map<const MatR<double>> cs0(pr.theta.data() + pr.P(), pr.B, pr.arch.n_cs);
  MatR<double> io0 = pr.teacher.topRows(pr.B);
  MatR<double> g = generate<double>(pr.arch, p, cs0, io0, pr.T);
  ASSERT_EQ(g.rows(), long(pr.T) * pr.B);
  EXPECT_EQ(g.topRows(pr.B), io0);
  // The teacher beyond frame 0 must not matter in closed loop.
  MatR<double> noisy = pr.teacher;
  noisy.bottomRows(noisy.rows() - pr.B).setConstant(0.5);
  Trajectory<double> t1, t2;
  forward<double>(pr.arch, p, cs0, pr.teacher, 0.0, pr.T, t1);
  forward<double>(pr.arch, p, cs0, noisy, 0.0, pr.T, t2);
  EXPECT_EQ(t1.Y, t2.Y);
  EXPECT_EQ(g.bottomRows(pr.B), t1.y(pr.T - 1).leftCols(pr.arch.n_io));
}

TEST(MtrnnGradient, BadShapesAreRefused) {
  Problem pr(9);
  ParamsView<double> p(pr.theta.data(), pr.arch.N());
  MatR<double> cs0 = MatR<double>::Zero(pr.B, pr.arch.n_cs + 1);
  Trajectory<double> tr;
  EXPECT_THROW(forward<double>(pr.arch, p, cs0, pr.teacher, 1.0, pr.T, tr), std::invalid_argument);
  MatR<double> cs_ok = MatR<double>::Zero(pr.B, pr.arch.n_cs);
  EXPECT_THROW(forward<double>(pr.arch, p, cs_ok, pr.teacher, 1.5, pr.T, tr), std::invalid_argument);
  EXPECT_THROW(forward<double>(pr.arch, p, cs_ok, pr.teacher.leftCols(2), 1.0, pr.T, tr), std::invalid_argument);
  EXPECT_THROW(Architecture::grouped(3, 4, 2, 0.5, 3.0, 7.0, 2), std::invalid_argument);
}

TEST(MtrnnKernels, FastEqualsNaiveReference) {
  std::mt19937 rng(12);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const int shapes[][3] = {{36, 82, 82}, {7, 17, 13}, {1, 16, 5}, {13, 33, 40}, {5, 3, 9}, {6, 48, 100}, {3, 1030, 7}};
  for (const auto& sh : shapes) {
    const int m = sh[0], n = sh[1], k = sh[2];
    std::vector<float> A(size_t(m) * k), At(size_t(k) * m), B(size_t(k) * n);
    for (auto& x : A) x = u(rng);
    for (int i = 0; i < m; ++i)
      for (int p = 0; p < k; ++p) At[size_t(p) * m + i] = A[size_t(i) * k + p];
    for (auto& x : B) x = u(rng);
    std::vector<float> C0(size_t(m) * n), C1, C2, C3;
    for (auto& x : C0) x = u(rng);  // the kernels accumulate into C
    C1 = C2 = C3 = C0;
    kernel::gemm_nn_acc(m, n, k, A.data(), k, B.data(), n, C1.data(), n);
    kernel::gemm_nn_acc_reference(m, n, k, A.data(), k, B.data(), n, C2.data(), n);
    kernel::gemm_tn_acc(m, n, k, At.data(), m, B.data(), n, C3.data(), n);
    for (size_t q = 0; q < C0.size(); ++q) {
      ASSERT_NEAR(C1[q], C2[q], 1e-4f * k) << "nn " << m << "x" << n << "x" << k << " at " << q;
      ASSERT_NEAR(C3[q], C2[q], 1e-4f * k) << "tn " << m << "x" << n << "x" << k << " at " << q;
    }
  }
  // gemm_tn_acc's last n % 16 columns go transposed when m >= 16 (m past 256: in passes of 256, the
  // last sliver by the plain loops); gemm_nn_set's as dot products with B^T when it is given.
  const int more[][3] = {{82, 82, 1287}, {16, 17, 30}, {300, 35, 21}, {261, 50, 9}, {40, 19, 64}, {9, 82, 82},
                         {9, 81, 82}, {4, 20, 17}, {7, 35, 200}, {10, 16, 3}};
  for (const auto& sh : more) {
    const int m = sh[0], n = sh[1], k = sh[2];
    std::vector<float> A(size_t(m) * k), At(size_t(k) * m), B(size_t(k) * n), Bt(size_t(n) * k), bias(static_cast<size_t>(n));
    for (auto& x : A) x = u(rng);
    for (int i = 0; i < m; ++i)
      for (int p = 0; p < k; ++p) At[size_t(p) * m + i] = A[size_t(i) * k + p];
    for (auto& x : B) x = u(rng);
    for (int p = 0; p < k; ++p)
      for (int j = 0; j < n; ++j) Bt[size_t(j) * k + p] = B[size_t(p) * n + j];
    for (auto& x : bias) x = u(rng);
    std::vector<float> C0(size_t(m) * n);
    for (auto& x : C0) x = u(rng);
    std::vector<float> ref = C0, tn = C0, ref_set(size_t(m) * n, 0.f), plain(size_t(m) * n, 7.f), dots = plain,
                       biased = plain, ref_bias(size_t(m) * n);
    kernel::gemm_nn_acc_reference(m, n, k, A.data(), k, B.data(), n, ref.data(), n);
    kernel::gemm_tn_acc(m, n, k, At.data(), m, B.data(), n, tn.data(), n);
    kernel::gemm_nn_acc_reference(m, n, k, A.data(), k, B.data(), n, ref_set.data(), n);
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) ref_bias[size_t(i) * n + j] = bias[size_t(j)] + ref_set[size_t(i) * n + j];
    kernel::gemm_nn_set(m, n, k, A.data(), k, B.data(), n, nullptr, plain.data(), n);
    kernel::gemm_nn_set(m, n, k, A.data(), k, B.data(), n, nullptr, dots.data(), n, Bt.data(), k);
    kernel::gemm_nn_set(m, n, k, A.data(), k, B.data(), n, bias.data(), biased.data(), n, Bt.data(), k);
    for (size_t q = 0; q < C0.size(); ++q) {
      ASSERT_NEAR(tn[q], ref[q], 1e-4f * k) << "tn " << m << "x" << n << "x" << k << " at " << q;
      ASSERT_NEAR(plain[q], ref_set[q], 1e-4f * k) << "nn set " << m << "x" << n << "x" << k << " at " << q;
      ASSERT_NEAR(dots[q], ref_set[q], 1e-4f * k) << "nn set, B^T " << m << "x" << n << "x" << k << " at " << q;
      ASSERT_NEAR(biased[q], ref_bias[q], 1e-4f * k) << "nn bias, B^T " << m << "x" << n << "x" << k << " at " << q;
    }
    // without B^T, C = A B is bit for bit C = 0 followed by C += A B
    std::vector<float> zero_acc(size_t(m) * n, 0.f);
    kernel::gemm_nn_acc(m, n, k, A.data(), k, B.data(), n, zero_acc.data(), n);
    for (size_t q = 0; q < C0.size(); ++q) ASSERT_EQ(plain[q], zero_acc[q]) << m << "x" << n << "x" << k << " at " << q;
  }
  {  // the two small helpers
    const int m = 11, n = 37;
    std::vector<float> src(size_t(m) * 50), dst(size_t(m) * 40, -1.f), sums(size_t(n), 0.5f);
    for (auto& x : src) x = u(rng);
    kernel::copy_rows(m, n, src.data(), 50, dst.data(), 40);
    kernel::column_sums_acc(m, n, src.data(), 50, sums.data());
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < 40; ++j) ASSERT_EQ(dst[size_t(i) * 40 + j], j < n ? src[size_t(i) * 50 + j] : -1.f) << i << ", " << j;
    for (int j = 0; j < n; ++j) {
      double s = 0.5;
      for (int i = 0; i < m; ++i) s += src[size_t(i) * 50 + j];
      ASSERT_NEAR(sums[size_t(j)], s, 1e-5) << j;
    }
  }
  for (float x : {-9.f, -3.f, -0.5f, -1e-5f, 0.f, 2e-4f, 0.1f, 1.f, 4.f, 20.f})
    EXPECT_NEAR(kernel::tanh_approx(x), std::tanh(x), 2e-7f * std::max(1.f, std::abs(x))) << x;
}

// Every row of C is summed in the same order whatever block of rows holds it (blocks of up to 11
// rows), so a batch split anywhere gives the same rows bit for bit.
TEST(MtrnnKernels, RowsDoNotDependOnTheBatch) {
  std::mt19937 rng(13);
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  const int n = 82, k = 82;
  std::vector<float> B(size_t(k) * n), Bt(size_t(n) * k), bias(static_cast<size_t>(n));
  for (auto& x : B) x = u(rng);
  for (int p = 0; p < k; ++p)
    for (int j = 0; j < n; ++j) Bt[size_t(j) * k + p] = B[size_t(p) * n + j];
  for (auto& x : bias) x = u(rng);
  for (int m : {1, 2, 3, 5, 6, 7, 9, 10, 11, 12, 13, 17, 22, 23, 32, 36, 82}) {
    std::vector<float> A(size_t(m) * k), At(size_t(k) * m), C0(size_t(m) * n);
    for (auto& x : A) x = u(rng);
    for (int i = 0; i < m; ++i)
      for (int p = 0; p < k; ++p) At[size_t(p) * m + i] = A[size_t(i) * k + p];
    for (auto& x : C0) x = u(rng);
    std::vector<float> whole = C0, whole_t = C0, whole_d(size_t(m) * n);
    kernel::gemm_nn_acc(m, n, k, A.data(), k, B.data(), n, whole.data(), n);
    kernel::gemm_tn_acc(m, n, k, At.data(), m, B.data(), n, whole_t.data(), n);
    kernel::gemm_nn_set(m, n, k, A.data(), k, B.data(), n, bias.data(), whole_d.data(), n, Bt.data(), k);
    for (int i = 0; i < m; ++i) {  // row i alone
      std::vector<float> row(C0.begin() + long(i) * n, C0.begin() + long(i + 1) * n), row_t = row, row_d(static_cast<size_t>(n));
      kernel::gemm_nn_acc(1, n, k, A.data() + long(i) * k, k, B.data(), n, row.data(), n);
      kernel::gemm_tn_acc(1, n, k, At.data() + i, m, B.data(), n, row_t.data(), n);
      kernel::gemm_nn_set(1, n, k, A.data() + long(i) * k, k, B.data(), n, bias.data(), row_d.data(), n, Bt.data(), k);
      for (int j = 0; j < n; ++j) {
        ASSERT_EQ(row[size_t(j)], whole[size_t(i) * n + j]) << "nn, m " << m << ", row " << i << ", column " << j;
        ASSERT_EQ(row_t[size_t(j)], whole_t[size_t(i) * n + j]) << "tn, m " << m << ", row " << i << ", column " << j;
        ASSERT_EQ(row_d[size_t(j)], whole_d[size_t(i) * n + j]) << "nn B^T, m " << m << ", row " << i << ", column " << j;
      }
    }
  }
}

// The two elementwise kernels over a whole (m, n) block against their formulas, element by element,
// with and without the gradient from the next step, the loss targets and the loss weights.
TEST(MtrnnKernels, ElementwiseStepsMatchTheirFormulas) {
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(-1.f, 1.f), pos(0.05f, 1.f);
  const int m = 9, n = 82, n_io = 26;
  const long count = long(m) * n;
  auto random = [&](long len, auto& dist) {
    std::vector<float> v(static_cast<size_t>(len));
    for (auto& x : v) x = dist(rng);
    return v;
  };
  const size_t cells = static_cast<size_t>(count);
  std::vector<float> decay(cells), inv(cells), fb(cells);
  const float io_feedback = 0.7f;
  for (long q = 0; q < count; ++q) {
    const int j = int(q % n);
    const float tau = j < n_io ? 1.f : (j < 76 ? 5.f : 40.f);
    decay[size_t(q)] = 1.f - 1.f / tau;
    inv[size_t(q)] = 1.f / tau;
    fb[size_t(q)] = j < n_io ? io_feedback : 1.f;
  }
  {
    const auto Z = random(count, u), U0 = random(count, u);
    std::vector<float> U = U0, Y(cells);
    kernel::leaky_tanh_forward(count, decay.data(), inv.data(), Z.data(), U.data(), Y.data());
    for (long q = 0; q < count; ++q) {
      const double v = double(decay[size_t(q)]) * U0[size_t(q)] + double(inv[size_t(q)]) * Z[size_t(q)];
      ASSERT_NEAR(U[size_t(q)], v, 1e-6) << q;
      ASSERT_NEAR(Y[size_t(q)], std::tanh(v), 1e-6) << q;
    }
  }
  const auto Y = random(count, u), R = random(long(m) * n_io, u), w = random(n_io, pos), dX = random(count, u),
             dU0 = random(count, u);
  for (int key = 0; key < 8; ++key) {
    const bool has_dx = key & 4, has_r = key & 2, has_w = key & 1;
    std::vector<float> dU = dU0, dZ(cells, 123.f), R_rows(cells, 0.f), w_rows(cells, 0.f);
    double E = 0.0, E_ref = 0.0;
    for (int i = 0; i < m; ++i)  // the targets and weights per element: the IO columns, w = 0 elsewhere
      for (int j = 0; j < n_io; ++j) {
        R_rows[size_t(i) * n + j] = R[size_t(i) * n_io + j];
        w_rows[size_t(i) * n + j] = has_w ? w[size_t(j)] : 1.f;
        const double e = double(Y[size_t(i) * n + j]) - R[size_t(i) * n_io + j];
        E_ref += (has_w ? w[size_t(j)] : 1.0) * e * e;
      }
    kernel::bptt_step(count, fb.data(), decay.data(), inv.data(), Y.data(), has_r ? R_rows.data() : nullptr,
                      has_r ? w_rows.data() : nullptr, has_dx ? dX.data() : nullptr, dU.data(), dZ.data(), &E);
    if (has_r) EXPECT_NEAR(E, E_ref, 1e-5 * E_ref) << "case " << key;
    else EXPECT_EQ(E, 0.0) << "case " << key;
    for (int i = 0; i < m; ++i)
      for (int j = 0; j < n; ++j) {
        const size_t q = size_t(i) * n + j;
        double dy = has_dx ? double(j < n_io ? io_feedback : 1.f) * dX[q] : 0.0;
        if (has_r && j < n_io) dy += 2.0 * (has_w ? w[size_t(j)] : 1.f) * (double(Y[q]) - R[size_t(i) * n_io + j]);
        const double g = dy * (1.0 - double(Y[q]) * Y[q]) + double(decay[q]) * dU0[q];
        ASSERT_NEAR(dU[q], g, 1e-5) << "case " << key << " at (" << i << ", " << j << ")";
        ASSERT_NEAR(dZ[q], g * inv[q], 1e-5) << "case " << key << " at (" << i << ", " << j << ")";
      }
  }
}
