#include "axzb/solvers/internal/quaternions.h"

#include <algorithm>
#include <cmath>

namespace axzb::internal {

PairQuaternions ConsistentQuaternions(const std::vector<PosePair>& pairs) {
  const size_t n = pairs.size();
  PairQuaternions q;
  for (const PosePair& pair : pairs) {
    Eigen::Quaterniond a(pair.A.rotation), b(pair.B.rotation);
    a.normalize();
    b.normalize();
    if (a.w() < 0.0) a.coeffs() = -a.coeffs();
    q.a.push_back(a);
    q.b.push_back(b);
  }
  // A station's sign is fixed from an already fixed station j through
  // a_j . a_i = b_j . b_i, when that test is reliable: weight
  // min(|a_i . a_j|, |b_i . b_j|) >= kReliable, a relative rotation of at
  // most 120 degrees. Stations without such a partner wait for later ones;
  // when none is left, the waiting station with the best edge is fixed.
  constexpr double kReliable = 0.5;
  const auto weight = [&q](size_t i, size_t j) {
    return std::min(std::abs(q.a[i].dot(q.a[j])), std::abs(q.b[i].dot(q.b[j])));
  };
  const auto fix = [&q](size_t i, size_t j) {
    if (q.a[i].dot(q.a[j]) * q.b[i].dot(q.b[j]) < 0.0) q.b[i].coeffs() = -q.b[i].coeffs();
  };
  std::vector<size_t> fixed = {0};
  std::vector<size_t> pending;
  for (size_t i = 1; i < n; ++i) pending.push_back(i);
  while (!pending.empty()) {
    std::vector<size_t> waiting;
    for (size_t i : pending) {
      const auto partner = std::find_if(fixed.begin(), fixed.end(),
                                        [&](size_t j) { return weight(i, j) >= kReliable; });
      if (partner == fixed.end()) {
        waiting.push_back(i);
      } else {
        fix(i, *partner);
        fixed.push_back(i);
      }
    }
    if (!waiting.empty() && waiting.size() == pending.size()) {
      size_t best_i = 0, best_j = 0;
      double best = -1.0;
      for (size_t k = 0; k < waiting.size(); ++k) {
        for (size_t j : fixed) {
          if (weight(waiting[k], j) > best) {
            best = weight(waiting[k], j);
            best_i = k;
            best_j = j;
          }
        }
      }
      fix(waiting[best_i], best_j);
      fixed.push_back(waiting[best_i]);
      waiting.erase(waiting.begin() + best_i);
    }
    pending = waiting;
  }
  return q;
}

}  // namespace axzb::internal
