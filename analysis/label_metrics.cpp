#include "analysis/label_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace cslens::analysis {

Contingency contingency(const Labeling& truth, const Labeling& pred) {
  if (truth.n() != pred.n())
    throw std::invalid_argument("labelings differ in length: " + std::to_string(truth.n()) + " truth labels but " +
                                std::to_string(pred.n()) + " predicted labels");
  const int R0 = truth.k(), C0 = pred.k();
  Contingency t;
  t.n = truth.n();
  // Count into a dense table when it is small, else sort the (r, c) keys.
  std::vector<std::pair<int64_t, int64_t>> keyed;  // (key = r * C0 + c, count)
  if (int64_t(R0) * C0 <= (int64_t(1) << 24)) {
    std::vector<int64_t> dense(size_t(R0) * C0, 0);  // (R0, C0)
    for (int i = 0; i < truth.n(); ++i) ++dense[size_t(truth.codes[i]) * C0 + pred.codes[i]];
    for (size_t k = 0; k < dense.size(); ++k)
      if (dense[k]) keyed.push_back({int64_t(k), dense[k]});
  } else {
    std::vector<int64_t> keys(truth.n());
    for (int i = 0; i < truth.n(); ++i) keys[i] = int64_t(truth.codes[i]) * C0 + pred.codes[i];
    std::sort(keys.begin(), keys.end());
    for (size_t i = 0; i < keys.size();) {
      size_t j = i;
      while (j < keys.size() && keys[j] == keys[i]) ++j;
      keyed.push_back({keys[i], int64_t(j - i)});
      i = j;
    }
  }
  // Renumber present classes and clusters densely (as np.unique over the data).
  std::vector<int> rmap(R0, -1), cmap(C0, -1);
  for (auto& [key, cnt] : keyed) rmap[key / C0] = 0, cmap[key % C0] = 0;
  int R = 0, C = 0;
  for (auto& v : rmap) if (v == 0) v = R++;
  for (auto& v : cmap) if (v == 0) v = C++;
  t.a.assign(R, 0);
  t.b.assign(C, 0);
  for (auto& [key, cnt] : keyed) {
    int r = rmap[key / C0], c = cmap[key % C0];
    t.cells.push_back({r, c, cnt});
    t.a[r] += cnt;
    t.b[c] += cnt;
  }
  return t;
}

double purity(const Contingency& t) {
  if (t.n == 0) return 1.0;
  std::vector<int64_t> best(t.b.size(), 0);  // (C) majority count per cluster
  for (const auto& e : t.cells) best[e.c] = std::max(best[e.c], e.count);
  int64_t s = 0;
  for (auto v : best) s += v;
  return double(s) / double(t.n);
}

double adjusted_rand(const Contingency& t) {
  // Pair confusion matrix, exact in 128-bit integers (scikit-learn's pair_confusion_matrix).
  using I = __int128;
  I n = t.n, sum_sq = 0, row_dot = 0, col_dot = 0;
  for (const auto& e : t.cells) {
    sum_sq += I(e.count) * e.count;
    row_dot += I(e.count) * t.b[e.c];  // sum_rc n_rc b_c
    col_dot += I(e.count) * t.a[e.r];  // sum_rc n_rc a_r
  }
  I tp = sum_sq - n, fp = row_dot - sum_sq, fn = col_dot - sum_sq, tn = n * n - fp - fn - sum_sq;
  if (fn == 0 && fp == 0) return 1.0;
  long double num = 2.0L * (static_cast<long double>(tp * tn - fn * fp));
  long double den = static_cast<long double>((tp + fn) * (fn + tn) + (tp + fp) * (fp + tn));
  return static_cast<double>(num / den);
}

double entropy_of(const std::vector<int64_t>& sizes) {
  double total = 0;
  int nonzero = 0;
  for (auto s : sizes) total += double(s), nonzero += s > 0;
  if (total == 0) return 1.0;   // scikit-learn: entropy of no labels is 1
  if (nonzero == 1) return 0.0;
  double h = 0, lt = std::log(total);
  for (auto s : sizes)
    if (s > 0) h -= (double(s) / total) * (std::log(double(s)) - lt);  // -p log p, log(a/b) = log a - log b
  return h;
}

double mutual_info(const Contingency& t) {
  if (t.a.size() == 1 || t.b.size() == 1) return 0.0;
  const double lsum = std::log(double(t.n));
  double mi = 0;
  for (const auto& e : t.cells) {
    double p = double(e.count) / double(t.n);  // n_rc / N
    // log_outer = -log(a_r b_c) + 2 log N
    double log_outer = -std::log(double(t.a[e.r]) * double(t.b[e.c])) + lsum + lsum;
    double term = p * (std::log(double(e.count)) - lsum) + p * log_outer;
    if (std::abs(term) >= std::numeric_limits<double>::epsilon()) mi += term;
  }
  return std::max(mi, 0.0);
}

namespace {

// log of the hypergeometric pmf P(n_rc = m | a, b, N).
inline double log_hyper(double m, double a, double b, double N) {
  return std::lgamma(a + 1) + std::lgamma(b + 1) + std::lgamma(N - a + 1) + std::lgamma(N - b + 1) -
         std::lgamma(N + 1) - std::lgamma(m + 1) - std::lgamma(a - m + 1) - std::lgamma(b - m + 1) -
         std::lgamma(N - a - b + m + 1);
}

}  // namespace

double expected_mutual_info_naive(const Contingency& t) {
  const double N = double(t.n);
  double emi = 0;
  for (auto ai : t.a)
    for (auto bj : t.b) {
      const double a = double(ai), b = double(bj);
      int64_t lo = std::max<int64_t>(1, ai + bj - t.n), hi = std::min(ai, bj);
      for (int64_t m = lo; m <= hi; ++m) {
        double dm = double(m);
        // (m/N) log(N m / (a b)) P(m)
        emi += dm / N * (std::log(N) + std::log(dm) - std::log(a) - std::log(b)) * std::exp(log_hyper(dm, a, b, N));
      }
    }
  return emi;
}

double expected_mutual_info(const Contingency& t) {
  const double N = double(t.n);
  const double logN = std::log(N);
  constexpr double kNegligible = 1e-18;  // pmf terms below this fraction of the mode's are dropped
  double emi = 0;
  for (auto ai : t.a)
    for (auto bj : t.b) {
      const double a = double(ai), b = double(bj);
      const int64_t lo = std::max<int64_t>(1, ai + bj - t.n), hi = std::min(ai, bj);
      if (lo > hi) continue;
      int64_t mode = static_cast<int64_t>(std::floor((a + 1) * (b + 1) / (N + 2)));
      mode = std::clamp(mode, lo, hi);
      const double la = std::log(a), lb = std::log(b);
      auto term = [&](int64_t m, double p) { return double(m) / N * (logN + std::log(double(m)) - la - lb) * p; };
      const double p_mode = std::exp(log_hyper(double(mode), a, b, N));
      double s = term(mode, p_mode);
      // Upwards: P(m+1)/P(m) = (a-m)(b-m) / ((m+1)(N-a-b+m+1)).
      double p = p_mode;
      for (int64_t m = mode; m < hi; ++m) {
        double dm = double(m);
        p *= (a - dm) * (b - dm) / ((dm + 1) * (N - a - b + dm + 1));
        if (p < kNegligible * p_mode) break;
        s += term(m + 1, p);
      }
      // Downwards: P(m-1)/P(m) = m (N-a-b+m) / ((a-m+1)(b-m+1)).
      p = p_mode;
      for (int64_t m = mode; m > lo; --m) {
        double dm = double(m);
        p *= dm * (N - a - b + dm) / ((a - dm + 1) * (b - dm + 1));
        if (p < kNegligible * p_mode) break;
        s += term(m - 1, p);
      }
      emi += s;
    }
  return emi;
}

double nmi(const Contingency& t) {
  const size_t R = t.a.size(), C = t.b.size();
  if ((R == 1 && C == 1) || (R == 0 && C == 0)) return 1.0;
  double mi = mutual_info(t);
  if (mi == 0) return 0.0;
  double norm = 0.5 * (entropy_of(t.a) + entropy_of(t.b));
  return mi / norm;
}

double ami(const Contingency& t) {
  const size_t R = t.a.size(), C = t.b.size();
  if ((R == 1 && C == 1) || (R == 0 && C == 0)) return 1.0;
  double mi = mutual_info(t);
  double emi = expected_mutual_info(t);
  double norm = 0.5 * (entropy_of(t.a) + entropy_of(t.b));
  double den = norm - emi;
  const double eps = std::numeric_limits<double>::epsilon();
  den = den < 0 ? std::min(den, -eps) : std::max(den, eps);  // keep the sign, avoid 0/0
  return (mi - emi) / den;
}

LabelScores label_scores(const Labeling& truth, const Labeling& pred) {
  Contingency t = contingency(truth, pred);
  LabelScores s;
  s.purity = purity(t);
  s.ari = adjusted_rand(t);
  s.nmi = nmi(t);
  s.ami = ami(t);
  double hc = t.n == 0 ? 1.0 : entropy_of(t.a), hk = t.n == 0 ? 1.0 : entropy_of(t.b);
  double mi = mutual_info(t);
  s.homogeneity = hc != 0 ? mi / hc : 1.0;
  s.completeness = hk != 0 ? mi / hk : 1.0;
  s.v_measure = (s.homogeneity + s.completeness) == 0
                    ? 0.0
                    : 2.0 * s.homogeneity * s.completeness / (s.homogeneity + s.completeness);
  return s;
}

}  // namespace cslens::analysis
