#include "axzb/model/noise.h"

#include <algorithm>
#include <cmath>

#include "axzb/model/residual.h"
#include "axzb/numerics/statistics.h"

namespace axzb {
namespace {

double Sq(double x) { return x * x; }

// Isotropic noise on A with the floor every estimate shares: a zero part is
// floored relative to the other through the data's length scale (and
// absolutely), so that the model stays usable on exact data.
NoiseModel IsotropicOnA(double rotation_rad, double translation, double length) {
  NoiseModel model;
  model.A.rotation_rad = std::max({rotation_rad, 1e-9 * translation / length, 1e-15});
  model.A.translation = std::max({translation, 1e-9 * model.A.rotation_rad * length, 1e-15 * length});
  return model;
}

}  // namespace

bool HasNoiseScale(const NoiseModel& noise) {
  return noise.A.rotation_rad > 0.0 || noise.A.translation > 0.0 || noise.B.rotation_rad > 0.0 ||
         noise.B.translation > 0.0;
}

std::optional<NoiseModel> GivenNoise(const Problem& problem) {
  if (problem.noise && HasNoiseScale(*problem.noise)) return problem.noise;
  return std::nullopt;
}

NoiseModel EstimateNoise(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                         const std::vector<bool>& use) {
  double rot2 = 0.0, trans2 = 0.0;
  int k = 0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Vector6d e = PairError(pairs[i], X, Z);
    rot2 += e.head<3>().squaredNorm();
    trans2 += e.tail<3>().squaredNorm();
    ++k;
  }
  const double dof = std::max(1.0, 3.0 * k - 6.0);
  return IsotropicOnA(std::sqrt(rot2 / dof), std::sqrt(trans2 / dof), CharacteristicLength(pairs));
}

NoiseModel MedianNoiseEstimate(const std::vector<PosePair>& pairs, const Rigid3& X,
                               const Rigid3& Z, const std::vector<bool>& use) {
  static const double chi_square_3_median = ChiSquareQuantile(3, 0.5);
  std::vector<double> rot2, trans2;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    const Vector6d e = PairError(pairs[i], X, Z);
    rot2.push_back(e.head<3>().squaredNorm());
    trans2.push_back(e.tail<3>().squaredNorm());
  }
  const double length = CharacteristicLength(pairs);
  if (rot2.empty()) return IsotropicOnA(0.0, 0.0, length);
  return IsotropicOnA(std::sqrt(Median(rot2) / chi_square_3_median),
                      std::sqrt(Median(trans2) / chi_square_3_median), length);
}

NoiseModel FloorNoise(const NoiseModel& noise, double length) {
  NoiseModel out = noise;
  const double r_max = std::max(noise.A.rotation_rad, noise.B.rotation_rad);
  const double t_max = std::max(noise.A.translation, noise.B.translation);
  const double r_floor = r_max > 0 ? 1e-9 * r_max : 1e-9;
  const double t_floor = t_max > 0 ? 1e-9 * t_max : 1e-9 * std::max(r_max, 1e-9) * std::max(length, 1.0);
  for (NoiseLevel* level : {&out.A, &out.B}) {
    level->rotation_rad = std::max(level->rotation_rad, r_floor);
    level->translation = std::max(level->translation, t_floor);
  }
  return out;
}

RowNoise RowNoiseOf(const NoiseModel& noise, double tx_norm) {
  const double ra2 = Sq(noise.A.rotation_rad);
  RowNoise row;
  row.rotation = 2.0 / 3.0 * (ra2 + Sq(noise.B.rotation_rad));
  row.translation = Sq(noise.A.translation) + Sq(noise.B.translation) +
                    2.0 / 3.0 * ra2 * Sq(tx_norm);
  return row;
}

std::optional<double> BalanceLength(const RowNoise& row, double length_scale) {
  if (!(row.rotation > 1e-24 && row.translation > 1e-24 * Sq(length_scale))) return std::nullopt;
  return std::clamp(std::sqrt(row.translation / row.rotation), 1e-4 * length_scale,
                    1e4 * length_scale);
}

}  // namespace axzb
