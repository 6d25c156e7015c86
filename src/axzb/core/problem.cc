#include "axzb/core/problem.h"

#include <cmath>

namespace axzb {

std::vector<PosePair> ScaleTranslations(const std::vector<PosePair>& pairs,
                                        double factor) {
  std::vector<PosePair> scaled = pairs;
  for (PosePair& pair : scaled) {
    pair.A.translation *= factor;
    pair.B.translation *= factor;
  }
  return scaled;
}

double CharacteristicLength(const std::vector<PosePair>& pairs) {
  double sum = 0.0;
  for (const PosePair& pair : pairs) {
    sum += pair.A.translation.squaredNorm() + pair.B.translation.squaredNorm();
  }
  if (pairs.empty() || !(sum > 0.0) || !std::isfinite(sum)) return 1.0;
  return std::sqrt(sum / (2.0 * pairs.size()));
}

}  // namespace axzb
