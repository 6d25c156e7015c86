// Robust and classical statistics shared by the noise estimates, the robust
// path, the diagnostics, the drift check, the study and the benchmarks.
#ifndef AXZB_NUMERICS_STATISTICS_H_
#define AXZB_NUMERICS_STATISTICS_H_

#include <vector>

namespace axzb {

// The median of `values`: the mean of the middle two for an even count, NaN
// when empty. O(n) (nth_element).
double Median(std::vector<double> values);

// The distribution function of chi-square with `dof` >= 1 degrees of
// freedom at x >= 0: the regularized incomplete gamma function P(dof/2, x/2)
// by its series or continued fraction (Abramowitz and Stegun 6.5.29, 6.5.31),
// accurate in both tails.
double ChiSquareCdf(int dof, double x);

// The p-quantile of chi-square with `dof` >= 1 degrees of freedom, p in
// (0, 1), by bisection of ChiSquareCdf to a relative 1e-14.
double ChiSquareQuantile(int dof, double p);

}  // namespace axzb

#endif  // AXZB_NUMERICS_STATISTICS_H_
