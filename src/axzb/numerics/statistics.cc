#include "axzb/numerics/statistics.h"

#include <algorithm>
#include <cmath>

namespace axzb {

double Median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  const size_t h = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + h, v.end());
  if (v.size() % 2 == 1) return v[h];
  return 0.5 * (v[h] + *std::max_element(v.begin(), v.begin() + h));
}

double ChiSquareCdf(int dof, double x) {
  // The regularized lower incomplete gamma function P(a, y), a = dof / 2,
  // y = x / 2: its series below y = a + 1, else 1 - Q from Q's continued
  // fraction (modified Lentz), both to rounding.
  if (!(x > 0.0)) return 0.0;
  const double a = 0.5 * dof, y = 0.5 * x;
  const double log_prefix = a * std::log(y) - y - std::lgamma(a);
  if (y < a + 1.0) {
    double term = 1.0 / a, sum = term;
    for (int n = 1; n < 1000 && term > 1e-17 * sum; ++n) {
      term *= y / (a + n);
      sum += term;
    }
    return std::min(1.0, sum * std::exp(log_prefix));
  }
  constexpr double kTiny = 1e-300;
  double b = y + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int n = 1; n < 1000; ++n) {
    const double an = -n * (n - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::max(0.0, 1.0 - std::exp(log_prefix) * h);
}

double ChiSquareQuantile(int dof, double p) {
  double lo = 0.0, hi = 1.0;
  while (ChiSquareCdf(dof, hi) < p) hi *= 2.0;
  for (int k = 0; k < 200 && hi - lo > 1e-14 * hi; ++k) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(dof, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace axzb
