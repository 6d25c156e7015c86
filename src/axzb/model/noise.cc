#include "axzb/model/noise.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>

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

namespace {

// The residual covariance of the estimate's model, S_i = a P_r + c P_t +
// b G_i G_i^T (header), its three basis matrices for one pair.
struct VarianceBasis {
  Matrix6d V[3];
};

VarianceBasis BasisOf(const PosePair& pair, const Rigid3& X, const Rigid3& Z) {
  const Matrix6d J = NoiseBJacobian(pair, X, Z);
  const Eigen::Matrix<double, 6, 3> G = J.leftCols<3>();  // rotation noise of B
  VarianceBasis basis;
  basis.V[0].setZero();
  basis.V[0].topLeftCorner<3, 3>().setIdentity();
  basis.V[1] = G * G.transpose();
  basis.V[2].setZero();
  basis.V[2].bottomRightCorner<3, 3>().setIdentity();
  return basis;
}

}  // namespace

NoiseModel EstimateNoise(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                         const std::vector<bool>& use) {
  std::vector<Vector6d> e;
  std::vector<VarianceBasis> basis;
  double rot2 = 0.0, trans2 = 0.0;
  for (size_t i = 0; i < pairs.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    e.push_back(PairError(pairs[i], X, Z));
    basis.push_back(BasisOf(pairs[i], X, Z));
    rot2 += e.back().head<3>().squaredNorm();
    trans2 += e.back().tail<3>().squaredNorm();
  }
  const double length = CharacteristicLength(pairs);
  const int k = static_cast<int>(e.size());
  if (k == 0) return IsotropicOnA(0.0, 0.0, length);
  // 12 parameters fitted: the residuals of k pairs have 6 k - 12 degrees of
  // freedom (at least 1).
  const double dof_scale = 6.0 * k / std::max(1.0, 6.0 * k - 12.0);
  // All rotation noise on A: S_i = diag(a I, c I), whose maximum-likelihood
  // estimate is the mean squared residual per axis. The answer unless the
  // data determine B's share (below).
  const NoiseModel on_a = IsotropicOnA(std::sqrt(rot2 / (3.0 * k) * dof_scale),
                                       std::sqrt(trans2 / (3.0 * k) * dof_scale), length);
  // Fisher scoring on (a, b, c) of S_i = a V0 + b V1 + c V2 (Gaussian e_i):
  // score_k = 1/2 sum_i (e^T S^-1 V_k S^-1 e - tr(S^-1 V_k)),
  // F_kl = 1/2 sum_i tr(S^-1 V_k S^-1 V_l), from half the rotation noise on
  // each side.
  const double floor = 1e-30;
  Eigen::Vector3d theta(std::max(rot2 / (6.0 * k), floor), std::max(rot2 / (6.0 * k), floor),
                        std::max(trans2 / (3.0 * k), floor));
  Eigen::Matrix3d F = Eigen::Matrix3d::Zero();
  for (int iteration = 0; iteration < 50; ++iteration) {
    Eigen::Vector3d score = Eigen::Vector3d::Zero();
    F.setZero();
    for (int i = 0; i < k; ++i) {
      const Matrix6d S = theta(0) * basis[i].V[0] + theta(1) * basis[i].V[1] + theta(2) * basis[i].V[2];
      const Eigen::LDLT<Matrix6d> ldlt(S);
      const Vector6d u = ldlt.solve(e[i]);
      Matrix6d W[3];
      for (int a = 0; a < 3; ++a) W[a] = ldlt.solve(basis[i].V[a]);
      for (int a = 0; a < 3; ++a) {
        score(a) += 0.5 * (u.dot(basis[i].V[a] * u) - W[a].trace());
        for (int b = 0; b <= a; ++b) F(a, b) += 0.5 * (W[a] * W[b]).trace();
      }
    }
    F = F.selfadjointView<Eigen::Lower>();
    // B's rotation noise is told from A's only through the lever arm
    // |R_X^T t_X| (residual.h): when its basis matrix is (nearly) that of A,
    // the data cannot tell them apart.
    if (!(std::abs(F(0, 1)) < 0.999 * std::sqrt(F(0, 0) * F(1, 1)))) return on_a;
    Eigen::Vector3d step = F.ldlt().solve(score);
    if (!step.allFinite()) return on_a;
    // Stay in the cone of valid variances: at most halve any component.
    double t = 1.0;
    for (int a = 0; a < 3; ++a) {
      if (step(a) < 0.0 && theta(a) > 0.0) t = std::min(t, 0.5 * theta(a) / -step(a));
      if (step(a) < 0.0 && theta(a) <= 0.0) step(a) = 0.0;
    }
    const Eigen::Vector3d next = (theta + t * step).cwiseMax(floor);
    const bool small = ((next - theta).cwiseAbs().array() <= 1e-10 * theta.array()).all();
    theta = next;
    if (small) break;
  }
  // B's share counts only where the data determine it: its standard error
  // (from the Fisher information) below a quarter of it.
  const Eigen::Matrix3d C = F.inverse();
  if (!(C.allFinite() && std::sqrt(std::max(0.0, C(1, 1))) <= 0.25 * theta(1))) return on_a;
  NoiseModel model = IsotropicOnA(std::sqrt(theta(0) * dof_scale), std::sqrt(theta(2) * dof_scale), length);
  model.B.rotation_rad = std::sqrt(theta(1) * dof_scale);
  return model;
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
