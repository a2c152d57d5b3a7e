// The chi-square distribution: CDF through the regularised lower incomplete gamma function
// P(a, x) (series for x < a + 1, Lentz continued fraction otherwise, as in Numerical Recipes'
// formulas), and the quantile by bisection on the CDF (to ~1e-12 relative).
#pragma once

namespace cslens::analysis {

double regularized_gamma_p(double a, double x);  // P(a, x), a > 0, x >= 0
double chi2_cdf(double x, int dof);              // P(dof / 2, x / 2)
double chi2_quantile(double p, int dof);         // x with chi2_cdf(x) = p, 0 < p < 1

}  // namespace cslens::analysis
