#include "axzb/solvers/internal/quaternions.h"

#include <gtest/gtest.h>

#include "axzb/solvers/zhuang.h"
#include "test_util.h"

namespace axzb::internal {
namespace {

using testing::PaperData;
using testing::RotationErrorDeg;

// On exact data a_i x = s y b_i with one sign s for every pair.
TEST(ConsistentQuaternions, SignsAreConsistentAcrossPairs) {
  const Simulation sim = PaperData(40, NoiseCase::kNone, 13);
  const PairQuaternions q = ConsistentQuaternions(sim.problem.pairs);
  const Eigen::Quaterniond x(sim.X_true.rotation), y(sim.Z_true.rotation);
  const double s = (q.a[0] * x).coeffs().dot((y * q.b[0]).coeffs()) > 0.0 ? 1.0 : -1.0;
  for (size_t i = 0; i < q.a.size(); ++i) {
    EXPECT_GE(q.a[i].w(), 0.0);
    EXPECT_LT(((q.a[i] * x).coeffs() - s * (y * q.b[i]).coeffs()).norm(), 1e-12) << i;
  }
}

// Three stations 150 degrees apart: no partner passes the reliability
// threshold, so the best available edges decide.
TEST(ConsistentQuaternions, SignsAreConsistentWithoutAReliablePartner) {
  const Rigid3 X = PaperX(), Z = PaperZ();
  const double angle = 150.0 * kRadPerDeg;
  std::vector<PosePair> pairs;
  for (const Eigen::Vector3d& axis : {Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(1, 0, 0),
                                      Eigen::Vector3d(0, 1, 0)}) {
    const Rigid3 A(ExpSO3((pairs.empty() ? 0.0 : angle) * axis),
                   Eigen::Vector3d(100.0, -50.0 * pairs.size(), 700.0));
    pairs.push_back({A, Z.Inverse() * A * X});
  }
  const PairQuaternions q = ConsistentQuaternions(pairs);
  const Eigen::Quaterniond x(X.rotation), y(Z.rotation);
  const double s = (q.a[0] * x).coeffs().dot((y * q.b[0]).coeffs()) > 0.0 ? 1.0 : -1.0;
  for (size_t i = 0; i < q.a.size(); ++i) {
    EXPECT_LT(((q.a[i] * x).coeffs() - s * (y * q.b[i]).coeffs()).norm(), 1e-12) << i;
  }
  Problem p;
  p.pairs = pairs;
  const auto r = SolveZhuang(p);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_LT(RotationErrorDeg(r.X, X), 1e-9);
  EXPECT_LT(RotationErrorDeg(r.Z, Z), 1e-9);
}

}  // namespace
}  // namespace axzb::internal
