#include "axzb/numerics/translations.h"

#include <Eigen/Cholesky>

#include "axzb/numerics/vec.h"

namespace axzb {

void TranslationNormalEquations::Add(const PosePair& pair) {
  const Eigen::Matrix3d& Ra = pair.A.rotation;
  const Eigen::Vector3d& ta = pair.A.translation;
  const Eigen::Vector3d& tb = pair.B.translation;
  ++n_;
  rat_ra_.noalias() += Ra.transpose() * Ra;
  ra_ += Ra;
  ta_ += ta;
  rat_ta_.noalias() += Ra.transpose() * ta;
  tb_ += tb;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) ra_kron_tb_.block<3, 1>(3 * i, j).noalias() += Ra(i, j) * tb;
  }
}

StatusOr<Translations> TranslationNormalEquations::Solve(const Eigen::Matrix3d& R_Z) const {
  const Check degenerate = Check::Fail(
      Status::kDegenerate,
      "degenerate motion: the rotations of A are all equal or all about one axis; the "
      "translations are not determined");
  if (n_ == 0) return degenerate;
  Eigen::Matrix<double, 6, 6> N;
  N << rat_ra_, -ra_.transpose(), -ra_, n_ * Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 6, 1> rhs;
  rhs.head<3>() = ra_kron_tb_.transpose() * RowMajorVec(R_Z) - rat_ta_;  // sum R_A^T (R_Z t_B - t_A)
  rhs.tail<3>() = ta_ - R_Z * tb_;                                       // -sum (R_Z t_B - t_A)
  const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(N);
  const Eigen::Matrix<double, 6, 1> d = ldlt.vectorD().cwiseAbs();
  if (ldlt.info() != Eigen::Success || !(d.minCoeff() > kSingularTranslations * d.maxCoeff())) {
    return degenerate;
  }
  const Eigen::Matrix<double, 6, 1> t = ldlt.solve(rhs);
  if (!t.allFinite()) {
    return Check::Fail(Status::kInvalidInput,
                        "the translations overflow double precision (are the translations "
                        "of the input in a sane unit?)");
  }
  return Translations{t.head<3>(), t.tail<3>()};
}

Check TranslationNormalEquations::SolveInto(Rigid3* X, Rigid3* Z) const {
  const StatusOr<Translations> t = Solve(Z->rotation);
  if (t.ok()) {
    X->translation = t.value.t_X;
    Z->translation = t.value.t_Z;
  }
  return t.check;
}

StatusOr<Translations> SolveTranslations(const std::vector<PosePair>& pairs,
                                              const Eigen::Matrix3d& R_Z) {
  TranslationNormalEquations normal;
  for (const PosePair& pair : pairs) normal.Add(pair);
  return normal.Solve(R_Z);
}

Check SolveTranslationsInto(const std::vector<PosePair>& pairs, Rigid3* X, Rigid3* Z) {
  TranslationNormalEquations translations;
  for (const PosePair& pair : pairs) translations.Add(pair);
  return translations.SolveInto(X, Z);
}

}  // namespace axzb
