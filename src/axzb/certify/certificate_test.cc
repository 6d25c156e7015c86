#include "axzb/certify/certificate.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gtest/gtest.h>

#include "axzb/certify/internal/dual_bound.h"
#include "axzb/certify/internal/local_refine.h"
#include "axzb/certify/internal/reduced_cost.h"
#include "axzb/certify/internal/rotation_constraints.h"
#include "axzb/core/so3.h"
#include "axzb/numerics/translations.h"
#include "axzb/numerics/vec.h"
#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

// ---------------------------------------------------------------- instances

// A hard instance: the paper's robot, 3-12 stations, Gaussian rotation
// noise up to 40 degrees (on A, or on A and B), 1 mm translation noise;
// every third one in metres instead of millimetres.
Problem HardInstance(uint64_t seed) { return SimulateHardInstance(seed, 1000); }

Eigen::Matrix3d RandomRotation(std::mt19937* rng) {
  std::normal_distribution<double> normal;
  const Eigen::Quaterniond q(normal(*rng), normal(*rng), normal(*rng), normal(*rng));
  return q.normalized().toRotationMatrix();
}

// ------------------------------------------- an independent minimization of C

// C of docs/formats.md at rotations (R_X, R_Z), minimized over the translations
// by numerics/translations.h (the weights are the same for every pair, so
// the unweighted least squares is the weighted one).
double ContractCost(const Problem& problem, const ChordalWeights& w, const Eigen::Matrix3d& R_X,
                    const Eigen::Matrix3d& R_Z) {
  const StatusOr<Translations> t = SolveTranslations(problem.pairs, R_Z);
  if (!t.ok()) return std::numeric_limits<double>::infinity();
  double sum = 0.0;
  for (const PosePair& p : problem.pairs) {
    sum += w.rotation * (p.A.rotation * R_X - R_Z * p.B.rotation).squaredNorm();
    sum += w.translation * (p.A.rotation * t.value.t_X + p.A.translation - R_Z * p.B.translation -
                            t.value.t_Z)
                               .squaredNorm();
  }
  return sum;
}

// For a fixed R_Z the best R_X is a Procrustes problem: it maximizes
// trace(R_X^T sum R_A^T R_Z R_B).
Eigen::Matrix3d BestRx(const Problem& problem, const Eigen::Matrix3d& R_Z) {
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const PosePair& p : problem.pairs) M += p.A.rotation.transpose() * R_Z * p.B.rotation;
  return ProjectToSO3(M);
}

double CostOfRz(const Problem& problem, const ChordalWeights& w, const Eigen::Matrix3d& R_Z) {
  return ContractCost(problem, w, BestRx(problem, R_Z), R_Z);
}

// A dense multi-start search over R_Z (R_X and the translations in closed
// form): `samples` uniform rotations, then a derivative-free pattern search
// (R_Z Exp(+-step e_k), halving the step) from the best `starts` of them.
double DenseSearchMinimum(const Problem& problem, const ChordalWeights& w, int samples, int starts,
                          uint64_t seed) {
  std::mt19937 rng(static_cast<unsigned>(seed));
  std::vector<std::pair<double, Eigen::Matrix3d>> grid;
  for (int s = 0; s < samples; ++s) {
    const Eigen::Matrix3d R = RandomRotation(&rng);
    grid.push_back({CostOfRz(problem, w, R), R});
  }
  std::partial_sort(grid.begin(), grid.begin() + starts, grid.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  double best = std::numeric_limits<double>::infinity();
  for (int s = 0; s < starts; ++s) {
    Eigen::Matrix3d R = grid[s].second;
    double cost = grid[s].first;
    for (double step = 0.2; step > 1e-9;) {
      bool improved = false;
      for (int k = 0; k < 3; ++k) {
        for (double sign : {1.0, -1.0}) {
          const Eigen::Matrix3d next = R * ExpSO3(sign * step * Eigen::Vector3d::Unit(k));
          const double c = CostOfRz(problem, w, next);
          if (c < cost) {
            cost = c;
            R = next;
            improved = true;
          }
        }
      }
      if (!improved) step *= 0.5;
    }
    best = std::min(best, cost);
  }
  return best;
}

double Tolerance(double objective) { return 1e-6 * std::max(1.0, std::abs(objective)); }

// ------------------------------------------------------------ building blocks

TEST(ReduceTranslations, QuadraticFormIsTheCostAtTheBestTranslations) {
  std::mt19937 rng(2);
  const Problem problem = HardInstance(4);
  const ChordalWeights w = ChordalWeightsOf(problem, Rigid3(), Rigid3());
  ChordalProblem chordal;
  for (const PosePair& p : problem.pairs) chordal.terms.push_back({p.A, p.B, 0, 0, w.rotation, w.translation});
  const StatusOr<internal::ReducedCost> reduced = internal::ReduceTranslations(chordal);
  ASSERT_TRUE(reduced.ok()) << reduced.check.message;
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<Eigen::Matrix3d> R = {RandomRotation(&rng), RandomRotation(&rng)};
    const Eigen::VectorXd r = internal::StackRotations(R);
    const double quadratic = r.dot(reduced.value.Q * r);
    const double direct = ContractCost(problem, w, R[0], R[1]);
    EXPECT_NEAR(quadratic, direct, 1e-9 * direct);
    // Its translations are numerics/translations.h's.
    const internal::Unknowns u = internal::WithTranslations(reduced.value, R);
    const StatusOr<Translations> t = SolveTranslations(problem.pairs, R[1]);
    EXPECT_LT((u.X[0].translation - t.value.t_X).norm(), 1e-9 * (1.0 + t.value.t_X.norm()));
    EXPECT_LT((u.Z[0].translation - t.value.t_Z).norm(), 1e-9 * (1.0 + t.value.t_Z.norm()));
  }
}

TEST(RotationConstraints, HoldExactlyOnSO3AndRejectAReflection) {
  std::mt19937 rng(5);
  const std::vector<SparseSymmetric> A = internal::RotationConstraints(2);
  ASSERT_EQ(A.size(), 41u);
  const Eigen::VectorXd r = internal::StackRotations({RandomRotation(&rng), RandomRotation(&rng)});
  for (size_t c = 0; c + 1 < A.size(); ++c) EXPECT_NEAR(A[c].QuadraticForm(r), 0.0, 1e-14) << c;
  EXPECT_DOUBLE_EQ(A.back().QuadraticForm(r), 1.0);
  // -R is orthogonal but not a rotation: a handedness constraint fails.
  const Eigen::VectorXd reflected = internal::StackRotations({-RandomRotation(&rng), RandomRotation(&rng)});
  double violation = 0.0;
  for (size_t c = 0; c + 1 < A.size(); ++c) violation = std::max(violation, std::abs(A[c].QuadraticForm(reflected)));
  EXPECT_GT(violation, 0.5);
  // Linearly independent: the Gram matrix of the 41 constraints is regular.
  Eigen::MatrixXd vecs = Eigen::MatrixXd::Zero(19 * 19, 41);
  for (size_t c = 0; c < A.size(); ++c) {
    Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(19, 19);
    A[c].AddTo(1.0, &dense);
    vecs.col(c) = Eigen::Map<const Eigen::VectorXd>(dense.data(), dense.size());
  }
  EXPECT_EQ(Eigen::FullPivLU<Eigen::MatrixXd>(vecs).rank(), 41);
}

TEST(RefineRotations, EndsAtAStationaryPoint) {
  std::mt19937 rng(9);
  const Problem problem = HardInstance(7);
  const ChordalWeights w = ChordalWeightsOf(problem, Rigid3(), Rigid3());
  ChordalProblem chordal;
  for (const PosePair& p : problem.pairs) chordal.terms.push_back({p.A, p.B, 0, 0, w.rotation, w.translation});
  const internal::ReducedCost cost = internal::ReduceTranslations(chordal).value;
  const internal::RotationLocalMinimum local =
      internal::RefineRotations(cost.Q, {RandomRotation(&rng), RandomRotation(&rng)}, 100);
  auto f = [&](const Eigen::Matrix<double, 6, 1>& d) {
    const Eigen::VectorXd r = internal::StackRotations(
        {local.rotations[0] * ExpSO3(d.head<3>()), local.rotations[1] * ExpSO3(d.tail<3>())});
    return r.dot(cost.Q * r);
  };
  const double h = 1e-5;
  for (int k = 0; k < 6; ++k) {
    Eigen::Matrix<double, 6, 1> e = Eigen::Matrix<double, 6, 1>::Zero();
    e(k) = h;
    const double derivative = (f(e) - f(-e)) / (2 * h);
    EXPECT_NEAR(derivative, 0.0, 1e-6 * cost.Q.norm()) << k;
    EXPECT_GE(f(e), local.cost - 1e-9 * cost.Q.norm());  // a minimum, not a saddle
  }
}

// ------------------------------------------------------------- the contract

// Whenever a hard instance is certified, no rotation pair found by a dense
// multi-start search has a lower C; the bound is never above that search's
// minimum; the certified X, Z have the reported C.
TEST(Certify, CertifiedMeansNoLowerCostExists) {
  int certified = 0;
  const int trials = testing::Problems(40, 6);
  for (uint64_t seed = 0; seed < static_cast<uint64_t>(trials); ++seed) {
    const Problem problem = HardInstance(seed);
    // A deliberately poor candidate: the truth's neighbourhood is not given.
    std::mt19937 rng(static_cast<unsigned>(seed));
    const Rigid3 X0(RandomRotation(&rng), Eigen::Vector3d::Zero());
    const Rigid3 Z0(RandomRotation(&rng), Eigen::Vector3d::Zero());
    const StatusOr<Certificate> c = Certify(problem, X0, Z0);
    ASSERT_TRUE(c.ok()) << c.check.message;
    const ChordalWeights w = ChordalWeightsOf(problem, X0, Z0);
    EXPECT_DOUBLE_EQ(c.value.rotation_weight, w.rotation);
    const double search = DenseSearchMinimum(problem, w, 3000, 12, seed);
    EXPECT_LE(c.value.lower_bound, search + Tolerance(search)) << seed;
    EXPECT_NEAR(ContractCost(problem, w, c.value.X.rotation, c.value.Z.rotation), c.value.objective,
                1e-9 * c.value.objective);
    if (c.value.certified) {
      ++certified;
      EXPECT_LE(c.value.objective, search + Tolerance(search)) << "seed " << seed << ": certified "
                                                                << c.value.objective << " but the search found " << search;
    }
  }
  // The relaxation is tight on nearly all of them: the check above is not vacuous.
  EXPECT_GE(certified, testing::FullSize() ? trials * 9 / 10 : 1);
}

// A candidate started far away on purpose that ends in a local minimum
// above the global one is not certified, and its bound stays below the
// global minimum.
TEST(CertifyCandidate, ALocalMinimumThatIsNotGlobalIsNotCertified) {
  int local_minima = 0;
  for (uint64_t seed = 0; seed < static_cast<uint64_t>(testing::Problems(40, 8)); ++seed) {
    const Problem problem = HardInstance(seed);
    std::mt19937 rng(static_cast<unsigned>(seed + 77));
    const StatusOr<Certificate> global = Certify(problem, Rigid3(), Rigid3());
    ASSERT_TRUE(global.ok());
    if (!global.value.certified) continue;
    for (int start = 0; start < 8; ++start) {
      // Far away: a half turn about a random axis from the global minimizer.
      const Eigen::Vector3d axis = Eigen::Vector3d::Random().normalized();
      const Rigid3 X0(global.value.X.rotation * ExpSO3(3.0 * axis), global.value.X.translation);
      const Rigid3 Z0(global.value.Z.rotation * ExpSO3(-2.5 * axis.cross(Eigen::Vector3d::UnitZ()).normalized()),
                      global.value.Z.translation);
      CertifyOptions options;
      options.optimize_multipliers = start % 2 == 0;
      const StatusOr<Certificate> c = CertifyCandidate(problem, X0, Z0, options);
      ASSERT_TRUE(c.ok());
      EXPECT_FALSE(c.value.details.relaxation_solved);
      EXPECT_LE(c.value.lower_bound, global.value.objective + Tolerance(global.value.objective));
      if (c.value.objective > global.value.objective + 1e-4 * std::max(1.0, global.value.objective)) {
        ++local_minima;
        EXPECT_FALSE(c.value.certified) << "seed " << seed << ": a local minimum at " << c.value.objective
                                        << " certified; the global one is " << global.value.objective;
      }
    }
  }
  // The instances do have such local minima (counted over all 40).
  if (testing::FullSize()) EXPECT_GE(local_minima, 5);
}

// The full relaxation in CSDP's format, built here from the contract's cost
// (every residual a linear function of v = [vec R_X, vec R_Z, t_X, t_Z, h],
// the translations not eliminated) and the rotation constraints written out
// again; its optimum from Debian's csdp (coinor-csdp) is the certified C.
class CsdpReference {
 public:
  static constexpr int kDim = 25;

  static std::string Binary() {
    for (const char* path : {"/usr/bin/csdp", "/usr/local/bin/csdp"}) {
      if (std::filesystem::exists(path)) return path;
    }
    return "";
  }

  // CSDP's solution of min <C, Y> s.t. constraints, Y PSD: <C, Y> at its
  // primal Y (feasible to `primal_infeasibility`, so an upper bound of the
  // optimum up to that), NaN when csdp fails, and its accuracy: the
  // complementarity <Y, S> of its iterates, which bounds how far <C, Y> is
  // above the optimum. `size`: a guess of the optimum's size, to scale the
  // data so that CSDP's relative tolerances apply to the optimum.
  struct Optimum {
    double value = std::nan("");
    double accuracy = std::nan("");
    double primal_infeasibility = std::nan("");
  };
  static Optimum Solve(const Problem& original, const ChordalWeights& w, double size, const std::string& name) {
    // For CSDP's sake, two changes of variables that leave the optimum as it
    // is: the translations of A and of B centred (t_A - c_A, t_B - c_B: Z
    // absorbs them, Z' = T(-c_A) Z T(c_B)), and t_X, t_Z in units of the
    // data's length (v holds t / L).
    Problem problem = original;
    Eigen::Vector3d c_A = Eigen::Vector3d::Zero(), c_B = Eigen::Vector3d::Zero();
    for (const PosePair& p : problem.pairs) {
      c_A += p.A.translation / problem.pairs.size();
      c_B += p.B.translation / problem.pairs.size();
    }
    for (PosePair& p : problem.pairs) {
      p.A.translation -= c_A;
      p.B.translation -= c_B;
    }
    const double length = CharacteristicLength(problem.pairs);
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(kDim, kDim);
    for (const PosePair& p : problem.pairs) {
      Eigen::Matrix<double, 12, kDim> M;
      for (int k = 0; k < kDim; ++k) {
        Eigen::Matrix<double, kDim, 1> v = Eigen::Matrix<double, kDim, 1>::Zero();
        v(k) = 1.0;
        M.col(k) = Residual(p, w, length, v);
      }
      C += M.transpose() * M;
    }
    const double scale = std::max(size, 1e-3) / 100.0;
    std::vector<std::vector<std::array<double, 3>>> constraints;  // (i, j, value) with i <= j
    const int h = kDim - 1;
    for (int block : {0, 9}) {
      auto at = [block](int r, int c) { return block + 3 * r + c; };
      for (int a = 0; a < 3; ++a) {
        for (int b = a; b < 3; ++b) {
          std::vector<std::array<double, 3>> cols, rows;
          for (int k = 0; k < 3; ++k) {
            cols.push_back(Sym(at(k, a), at(k, b)));
            rows.push_back(Sym(at(a, k), at(b, k)));
          }
          if (a == b) {
            cols.push_back({double(h), double(h), -1.0});
            rows.push_back({double(h), double(h), -1.0});
          }
          constraints.push_back(cols);
          if (!(a == 2 && b == 2)) constraints.push_back(rows);
        }
      }
      // The third column is the cross product of the first two, and cyclically.
      for (int a = 0; a < 3; ++a) {
        const int b = (a + 1) % 3, c = (a + 2) % 3;
        for (int l = 0; l < 3; ++l) {
          const int l1 = (l + 1) % 3, l2 = (l + 2) % 3;
          std::array<double, 3> e1 = Sym(at(l1, a), at(l2, b)), e2 = Sym(at(l2, a), at(l1, b)),
                                e3 = Sym(at(l, c), h);
          e2[2] = -e2[2];
          e3[2] = -e3[2];
          constraints.push_back({e1, e2, e3});
        }
      }
    }
    constraints.push_back({{double(h), double(h), 1.0}});

    const std::filesystem::path dir =
        std::filesystem::temp_directory_path() / ("axzb_certify_test_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
    const std::string input = (dir / (name + ".dat-s")).string();
    std::ofstream f(input);
    f.precision(17);
    f << constraints.size() << "\n1\n" << kDim << "\n";
    for (size_t c = 0; c < constraints.size(); ++c) f << (c + 1 == constraints.size() ? 1.0 : 0.0) << " ";
    f << "\n";
    // CSDP maximizes <C0, Y>: C0 = -C / scale.
    for (int i = 0; i < kDim; ++i) {
      for (int j = i; j < kDim; ++j) {
        if (C(i, j) != 0.0) f << "0 1 " << i + 1 << " " << j + 1 << " " << -C(i, j) / scale << "\n";
      }
    }
    for (size_t c = 0; c < constraints.size(); ++c) {
      for (const auto& e : constraints[c]) {
        f << c + 1 << " 1 " << int(e[0]) + 1 << " " << int(e[1]) + 1 << " " << e[2] << "\n";
      }
    }
    f.close();
    const std::string output = (dir / (name + ".out")).string();
    const std::string command = Binary() + " " + input + " " + (dir / (name + ".sol")).string() + " > " + output + " 2>&1";
    std::system(command.c_str());
    std::ifstream log(output);
    std::string line;
    Optimum out;
    double primal = std::nan(""), dual = std::nan(""), xz = std::nan("");
    auto value = [&](const char* key, double* v) {
      if (line.rfind(key, 0) == 0) *v = std::stod(line.substr(std::string(key).size()));
    };
    while (std::getline(log, line)) {
      value("Primal objective value:", &primal);
      value("Dual objective value:", &dual);
      value("XZ Relative Gap:", &xz);
      value("Relative primal infeasibility:", &out.primal_infeasibility);
    }
    out.value = -primal * scale;
    out.accuracy = xz * (1.0 + std::abs(primal) + std::abs(dual)) * scale;
    log.close();
    std::filesystem::remove_all(dir);
    return out;
  }

 private:
  // A (col, row)-symmetric entry with the quadratic form's coefficient 1.
  static std::array<double, 3> Sym(int p, int q) {
    if (p == q) return {double(p), double(p), 1.0};
    return {double(std::min(p, q)), double(std::max(p, q)), 0.5};
  }

  // The residuals of one pair, weighted by sqrt(w), linear in v (with h).
  static Eigen::Matrix<double, 12, 1> Residual(const PosePair& p, const ChordalWeights& w, double length,
                                                 const Eigen::Matrix<double, kDim, 1>& v) {
    Eigen::Matrix3d Rx, Rz;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        Rx(r, c) = v(3 * r + c);
        Rz(r, c) = v(9 + 3 * r + c);
      }
    }
    const Eigen::Vector3d tx = length * v.segment<3>(18), tz = length * v.segment<3>(21);
    const double hom = v(24);
    const Eigen::Matrix3d E = p.A.rotation * Rx - Rz * p.B.rotation;
    Eigen::Matrix<double, 12, 1> out;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) out(3 * r + c) = std::sqrt(w.rotation) * E(r, c);
    }
    out.tail<3>() = std::sqrt(w.translation) *
                    (p.A.rotation * tx + p.A.translation * hom - Rz * p.B.translation - tz);
    return out;
  }
};

TEST(Certify, CertifiedCostIsTheOptimumOfAnIndependentSdp) {
  ASSERT_FALSE(CsdpReference::Binary().empty())
      << "csdp not found: install Debian's coinor-csdp (scripts/setup.sh does)";
  int compared = 0;
  const int instances = testing::Problems(12, 3);
  for (uint64_t seed = 0; seed < static_cast<uint64_t>(instances); ++seed) {
    const Problem problem = HardInstance(seed);
    const StatusOr<Certificate> c = Certify(problem, Rigid3(), Rigid3());
    ASSERT_TRUE(c.ok());
    const ChordalWeights w = ChordalWeightsOf(problem, Rigid3(), Rigid3());
    const CsdpReference::Optimum reference =
        CsdpReference::Solve(problem, w, c.value.objective, "seed" + std::to_string(seed));
    ASSERT_TRUE(std::isfinite(reference.value)) << "csdp failed on seed " << seed;
    ASSERT_LT(reference.primal_infeasibility, 1e-9) << seed;
    ASSERT_LT(reference.accuracy, 1e-4 * std::max(1.0, reference.value)) << seed;
    // The bound is below the relaxation's optimum, so below CSDP's feasible
    // value; a certified C equals the optimum: no lower than CSDP's value
    // minus its accuracy.
    EXPECT_LE(c.value.lower_bound, reference.value + Tolerance(reference.value)) << seed;
    if (c.value.certified) {
      ++compared;
      EXPECT_LE(c.value.objective, reference.value + Tolerance(reference.value)) << seed;
      EXPECT_GE(c.value.objective, reference.value - 2.0 * reference.accuracy - Tolerance(reference.value))
          << seed;
    }
  }
  EXPECT_GE(compared, testing::FullSize() ? 10 : 1);
}

// Units: the same data in metres and in millimetres (noise model scaled
// alike) give the same C, the same verdict and the same rotations.
TEST(Certify, DoesNotDependOnTheLengthUnit) {
  for (uint64_t seed : {1u, 5u, 13u}) {
    Problem mm = HardInstance(seed * 3);  // seeds that stay in millimetres
    Problem m = mm;
    m.pairs = ScaleTranslations(mm.pairs, 1e-3);
    m.noise->A.translation *= 1e-3;
    m.noise->B.translation *= 1e-3;
    const Certificate a = Certify(mm, Rigid3(), Rigid3()).value;
    const Certificate b = Certify(m, Rigid3(), Rigid3()).value;
    EXPECT_EQ(a.certified, b.certified);
    EXPECT_NEAR(a.objective, b.objective, 1e-8 * a.objective);
    EXPECT_LT(RotationAngle(a.X.rotation, b.X.rotation), 1e-6);
    EXPECT_LT((a.X.translation * 1e-3 - b.X.translation).norm(), 1e-9 * (1.0 + a.X.translation.norm()));
  }
}

// Precise data (0.01 degree and 0.01 mm, 1e5 below the stations' spread):
// C's curvature is 1e8 times its minimum, which the bound resolves in
// extended precision.
TEST(Certify, CertifiesPreciseData) {
  for (uint64_t seed : {1u, 2u, 3u}) {
    SimulationOptions o;
    o.num_stations = 10;
    o.distribution = NoiseDistribution::kGaussian;
    o.rotation_sigma_deg = 0.01;
    o.translation_sigma = 0.01;
    o.seed = seed;
    const Simulation sim = Simulate(o);
    const StatusOr<Certificate> c = Certify(sim.problem, sim.X_true, sim.Z_true);
    ASSERT_TRUE(c.ok());
    EXPECT_TRUE(c.value.certified) << seed << ": gap " << c.value.gap() << " at " << c.value.objective;
    EXPECT_TRUE(c.value.details.fast_certified) << seed;
  }
}

// Without a noise model the weights are those of the noise ml estimates at
// the candidate.
TEST(Certify, WithoutNoiseModelWeightsFromTheEstimatedNoise) {
  Problem problem = HardInstance(6);
  problem.noise.reset();
  const StatusOr<Certificate> c = Certify(problem, Rigid3(), Rigid3());
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c.value.noise_estimated);
  EXPECT_GT(c.value.rotation_weight, 0.0);
  EXPECT_TRUE(c.value.certified);
}

// The multi-unknown core: two X's and two Z's, each pair naming its own,
// with per-pair weights. Its terms for one (X, Z) alone are the single
// problem's, so with one X and one Z it agrees with Certify.
TEST(CertifyChordal, SeveralUnknownsTogether) {
  std::mt19937 rng(21);
  const std::vector<Rigid3> X = {Rigid3(RandomRotation(&rng), Eigen::Vector3d(10, 20, 30)),
                                 Rigid3(RandomRotation(&rng), Eigen::Vector3d(-5, 0, 40))};
  const std::vector<Rigid3> Z = {Rigid3(RandomRotation(&rng), Eigen::Vector3d(300, 0, 100)),
                                 Rigid3(RandomRotation(&rng), Eigen::Vector3d(0, 500, 0))};
  ChordalProblem problem;
  problem.num_x = 2;
  problem.num_z = 2;
  std::normal_distribution<double> normal;
  for (int i = 0; i < 16; ++i) {
    const int x = i % 2, z = (i / 2) % 2;
    const Rigid3 B(RandomRotation(&rng), Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 200);
    Rigid3 A = Z[z] * B * X[x].Inverse();
    const double sigma = (z == 0 ? 5.0 : 15.0) * kRadPerDeg;
    A.rotation = A.rotation * ExpSO3(sigma * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    A.translation += Eigen::Vector3d(normal(rng), normal(rng), normal(rng));
    problem.terms.push_back({A, B, x, z, 1.0 / (sigma * sigma), 1.0});
  }
  std::vector<Rigid3> X0(2), Z0(2);  // identity candidates, far from the truth
  const StatusOr<ChordalCertificate> c = CertifyChordal(problem, X0, Z0);
  ASSERT_TRUE(c.ok()) << c.check.message;
  EXPECT_TRUE(c.value.certified) << c.value.objective << " " << c.value.lower_bound;
  ASSERT_EQ(c.value.X.size(), 2u);
  ASSERT_EQ(c.value.Z.size(), 2u);
  for (int k = 0; k < 2; ++k) {
    EXPECT_LT(RotationAngle(c.value.X[k].rotation, X[k].rotation), 0.2);
    EXPECT_LT(RotationAngle(c.value.Z[k].rotation, Z[k].rotation), 0.2);
  }
  EXPECT_NEAR(ChordalObjective(problem, c.value.X, c.value.Z), c.value.objective, 1e-9 * c.value.objective);
  // The global minimum over all four: no truth-started refinement is lower.
  const StatusOr<ChordalCertificate> from_truth = CertifyChordal(problem, X, Z);
  EXPECT_GE(from_truth.value.objective, c.value.objective - Tolerance(c.value.objective));

  // One X and one Z: the same as the single-problem entry point.
  const Problem single = HardInstance(8);
  const ChordalWeights w = ChordalWeightsOf(single, Rigid3(), Rigid3());
  ChordalProblem one;
  for (const PosePair& p : single.pairs) one.terms.push_back({p.A, p.B, 0, 0, w.rotation, w.translation});
  const ChordalCertificate a = CertifyChordal(one, {Rigid3()}, {Rigid3()}).value;
  const Certificate b = Certify(single, Rigid3(), Rigid3()).value;
  EXPECT_DOUBLE_EQ(a.objective, b.objective);
  EXPECT_DOUBLE_EQ(a.lower_bound, b.lower_bound);
}

TEST(Certify, BadInputAndOptionsGetAOneLineMessage) {
  const Problem good = HardInstance(3);
  Problem too_few = good;
  too_few.pairs.resize(2);
  EXPECT_FALSE(Certify(too_few, Rigid3(), Rigid3()).ok());
  Problem nan = good;
  nan.pairs[1].A.translation(0) = std::nan("");
  const StatusOr<Certificate> bad = Certify(nan, Rigid3(), Rigid3());
  EXPECT_FALSE(bad.ok());
  EXPECT_NE(bad.check.message.find("pairs[1]"), std::string::npos) << bad.check.message;
  EXPECT_EQ(bad.check.message.find('\n'), std::string::npos);
  Rigid3 sheared;
  sheared.rotation(0, 1) = 0.5;
  const StatusOr<Certificate> bad_x = Certify(good, sheared, Rigid3());
  EXPECT_FALSE(bad_x.ok());
  EXPECT_NE(bad_x.check.message.find("candidate X"), std::string::npos) << bad_x.check.message;
  CertifyOptions options;
  options.relative_gap = 0.0;
  const StatusOr<Certificate> bad_options = Certify(good, Rigid3(), Rigid3(), options);
  EXPECT_EQ(bad_options.check.status, Status::kInvalidOptions);

  ChordalProblem chordal;
  chordal.num_x = 2;
  for (const PosePair& p : good.pairs) chordal.terms.push_back({p.A, p.B, 0, 0, 1.0, 1.0});
  const StatusOr<ChordalCertificate> unused = CertifyChordal(chordal, {Rigid3(), Rigid3()}, {Rigid3()});
  EXPECT_FALSE(unused.ok());
  EXPECT_NE(unused.check.message.find("X[1]"), std::string::npos) << unused.check.message;
  chordal.num_x = 1;
  chordal.terms[0].rotation_weight = -1.0;
  EXPECT_FALSE(CertifyChordal(chordal, {Rigid3()}, {Rigid3()}).ok());
}

}  // namespace
}  // namespace axzb
