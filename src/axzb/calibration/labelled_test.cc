#include "axzb/calibration/labelled.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>
#include <numeric>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/model/metrics.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/cell.h"
#include "axzb/simulation/simulator.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::RotationErrorDeg;
using testing::TranslationError;

// A cell: num_x targets on the flange (X), num_z fixed cameras (Z), every
// camera seeing every target at each of n flange poses (eye-to-hand: A =
// camera_from_target = Z B X^-1), Gaussian noise on A.
struct Cell {
  LabelledProblem problem;
  std::vector<Rigid3> X, Z;
};

Cell MakeCell(int num_x, int num_z, int n, double rotation_sigma_deg, double translation_sigma,
              uint64_t seed) {
  Rng rng(seed);
  Cell cell;
  const auto random_pose = [&](double spread) {
    const Eigen::Vector3d w(rng.Gaussian(), rng.Gaussian(), rng.Gaussian());
    const Eigen::Vector3d t(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
    return Rigid3(ExpSO3(w), spread * t);
  };
  for (int x = 0; x < num_x; ++x) {
    cell.X.push_back(random_pose(0.2));
    cell.problem.x_labels.push_back("tag_" + std::to_string(x));
  }
  for (int z = 0; z < num_z; ++z) {
    cell.Z.push_back(random_pose(2.0));
    cell.problem.z_labels.push_back("cam_" + std::to_string(z));
  }
  const std::vector<Rigid3> flange =
      RandomFlangePoses(n, seed + 1, Eigen::Vector3d(-0.5, -0.5, 0.2), Eigen::Vector3d(0.5, 0.5, 0.8), 0.6);
  const NoiseLevel noise{rotation_sigma_deg * kRadPerDeg, translation_sigma};
  for (const Rigid3& B : flange) {
    for (int x = 0; x < num_x; ++x) {
      for (int z = 0; z < num_z; ++z) {
        const Rigid3 A = Perturb(cell.Z[z] * B * cell.X[x].Inverse(), noise, NoiseDistribution::kGaussian, rng);
        cell.problem.pairs.push_back({A, B, x, z});
      }
    }
  }
  cell.problem.noise = NoiseModel{noise, NoiseLevel{}};
  return cell;
}

TEST(Labelled, RecoversEveryUnknownOfACell) {
  const Cell cell = MakeCell(3, 2, 12, 0.1, 0.001, 5);
  const LabelledCalibrationReport r = CalibrateLabelled(cell.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  ASSERT_EQ(r.X.size(), 3u);
  ASSERT_EQ(r.Z.size(), 2u);
  ASSERT_EQ(r.X_uncertainty.size(), 3u);
  for (int x = 0; x < 3; ++x) {
    EXPECT_LT(RotationErrorDeg(r.X[x], cell.X[x]), 5 * std::max(0.01, r.X_uncertainty[x].rotation_deg));
    EXPECT_LT(TranslationError(r.X[x], cell.X[x]), 5 * r.X_uncertainty[x].translation);
  }
  for (int z = 0; z < 2; ++z) {
    EXPECT_LT(RotationErrorDeg(r.Z[z], cell.Z[z]), 5 * std::max(0.01, r.Z_uncertainty[z].rotation_deg));
    EXPECT_LT(TranslationError(r.Z[z], cell.Z[z]), 5 * r.Z_uncertainty[z].translation);
  }
  EXPECT_EQ(r.graph.components, 1);
  EXPECT_EQ(r.graph.edges.size(), 6u);
  EXPECT_EQ(r.residuals.size(), cell.problem.pairs.size());
}

// The joint estimate of a shared unknown is better than any pair alone.
TEST(Labelled, AnUnknownSeenByMoreCamerasIsBetterDetermined) {
  const Cell cell = MakeCell(1, 4, 10, 0.2, 0.002, 9);
  const LabelledCalibrationReport joint = CalibrateLabelled(cell.problem);
  ASSERT_TRUE(joint.ok()) << joint.message;
  const CalibrationReport alone = Calibrate(PairProblem(cell.problem, 0, 0));
  ASSERT_TRUE(alone.result.ok());
  ASSERT_TRUE(alone.result.uncertainty.has_value());
  EXPECT_LT(joint.X_uncertainty[0].rotation_deg, 0.75 * alone.result.uncertainty->x_rotation_deg());
}

TEST(Labelled, ABadGraphIsAnErrorNamingTheUnknown) {
  Cell cell = MakeCell(2, 2, 6, 0.1, 0.001, 3);
  // A label used on both sides.
  LabelledProblem both = cell.problem;
  both.z_labels[1] = "tag_0";
  const LabelledCalibrationReport r1 = CalibrateLabelled(both);
  EXPECT_EQ(r1.status, Status::kInvalidInput);
  EXPECT_NE(r1.message.find("'tag_0' is used as an X"), std::string::npos) << r1.message;
  // An unknown with only two measurements.
  LabelledProblem few = cell.problem;
  few.x_labels.push_back("tag_9");
  few.pairs[0].x = 2;
  few.pairs[1].x = 2;
  const LabelledCalibrationReport r2 = CalibrateLabelled(few);
  EXPECT_EQ(r2.status, Status::kTooFewPairs);
  EXPECT_NE(r2.message.find("X 'tag_9' has only 2 measurements"), std::string::npos) << r2.message;
  // A method that solves one pair.
  CalibrateOptions shah;
  shah.method = Method::kShah;
  shah.caller = Caller::kCli;
  const LabelledCalibrationReport r3 = CalibrateLabelled(cell.problem, shah);
  EXPECT_EQ(r3.status, Status::kInvalidOptions);
  EXPECT_NE(r3.message.find("--method ml"), std::string::npos) << r3.message;
}

TEST(Labelled, OptionsItDoesNotImplementAreRefusedByName) {
  const Cell cell = MakeCell(2, 2, 6, 0.1, 0.001, 3);
  CalibrateOptions robust;
  robust.robust = true;
  robust.caller = Caller::kPython;
  const LabelledCalibrationReport r1 = CalibrateLabelled(cell.problem, robust);
  EXPECT_EQ(r1.status, Status::kInvalidOptions);
  EXPECT_EQ(r1.message, "robust=True is not available with labelled unknowns (x, z labels): solve without it");
  CalibrateOptions certify;
  certify.certify = true;
  certify.caller = Caller::kCli;
  EXPECT_EQ(CalibrateLabelled(cell.problem, certify).message,
            "--certify is not available with labelled unknowns (x, z labels): solve without it");
  CalibrateOptions repeat;
  repeat.repeat = 5;
  repeat.caller = Caller::kCli;
  EXPECT_EQ(CalibrateLabelled(cell.problem, repeat).message,
            "--repeat 5 is not available with labelled unknowns (x, z labels): solve once");
  EXPECT_TRUE(CalibrateLabelled(cell.problem).ok());
}

TEST(Labelled, ADisconnectedGraphIsSolvedPerComponentWithAWarning) {
  const Cell a = MakeCell(1, 1, 8, 0.1, 0.001, 4);
  const Cell b = MakeCell(1, 1, 8, 0.1, 0.001, 6);
  LabelledProblem both = a.problem;
  both.x_labels.push_back("tag_b");
  both.z_labels.push_back("cam_b");
  for (LabelledPair pair : b.problem.pairs) {
    pair.x = 1;
    pair.z = 1;
    both.pairs.push_back(pair);
  }
  const LabelledCalibrationReport r = CalibrateLabelled(both);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_EQ(r.graph.components, 2);
  ASSERT_FALSE(r.warnings.empty());
  EXPECT_NE(r.warnings[0].find("2 components"), std::string::npos);
  EXPECT_LT(RotationErrorDeg(r.X[1], b.X[0]), 1.0);
  EXPECT_LT(RotationErrorDeg(r.Z[0], a.Z[0]), 1.0);
}

// ------------------------------------------------------------ pooling ---

// A simulated cell (simulation/cell.h) with every fourth measurement of
// each camera-target pair held out.
struct HeldOut {
  CellSimulation sim;
  LabelledProblem train;
  std::vector<size_t> held;  // into sim.problem.pairs
};

HeldOut SplitCell(const CellOptions& options) {
  HeldOut h;
  h.sim = SimulateCell(options);
  h.train = h.sim.problem;
  h.train.pairs.clear();
  std::map<std::pair<int, int>, int> seen;
  for (size_t m = 0; m < h.sim.problem.pairs.size(); ++m) {
    const LabelledPair& pair = h.sim.problem.pairs[m];
    if (seen[{pair.x, pair.z}]++ % 4 == 3) {
      h.held.push_back(m);
    } else {
      h.train.pairs.push_back(pair);
    }
  }
  return h;
}

// How well (X, Z) predict the held-out measurements of pair (x, z): the RMS
// over them of the error of Z B^_m X^-1 against the noise-free A^_m, per
// axis in units of the noise of A (the truth of the simulation, so the
// measurement noise of the held-out poses does not blur the comparison).
double PredictionError(const HeldOut& h, int x, int z, const Rigid3& X, const Rigid3& Z) {
  const NoiseLevel& sigma = h.sim.problem.noise->A;
  double sum = 0.0;
  int count = 0;
  for (size_t m : h.held) {
    const LabelledPair& exact = h.sim.noise_free[m];
    if (exact.x != x || exact.z != z) continue;
    const Vector6d e = PairError({exact.A, exact.B}, X, Z);
    sum += e.head<3>().squaredNorm() / std::pow(sigma.rotation_rad, 2) +
           e.tail<3>().squaredNorm() / std::pow(sigma.translation, 2);
    ++count;
  }
  return std::sqrt(sum / (6.0 * count));
}

// Per linked camera-target pair: the prediction errors of the pooled
// estimate (the pair's own X_p, Z_p), of the strict one (the shared X, Z)
// and of the pair alone (Calibrate on its training measurements; infinity
// when they do not determine it).
struct PairComparison {
  std::vector<double> pooled, strict, alone;
  std::vector<bool> weak;
};

PairComparison Compare(const HeldOut& h, const LabelledCalibrationReport& pooled,
                       const LabelledCalibrationReport& strict) {
  PairComparison c;
  for (const PairUnknowns& own : pooled.pair_unknowns) {
    c.pooled.push_back(PredictionError(h, own.x, own.z, own.X, own.Z));
    c.strict.push_back(PredictionError(h, own.x, own.z, strict.X[own.x], strict.Z[own.z]));
    const CalibrationReport alone = Calibrate(PairProblem(h.train, own.x, own.z));
    c.alone.push_back(alone.result.ok() ? PredictionError(h, own.x, own.z, alone.result.X, alone.result.Z)
                                        : std::numeric_limits<double>::infinity());
    bool weak = false;
    for (const CellSimulation::Link& link : h.sim.links) {
      if (link.x == own.x && link.z == own.z) weak = link.weak;
    }
    c.weak.push_back(weak);
  }
  return c;
}

// The median of a / b over the pairs that `keep` selects.
double MedianRatio(const std::vector<double>& a, const std::vector<double>& b, const std::vector<bool>& keep) {
  std::vector<double> r;
  for (size_t i = 0; i < a.size(); ++i) {
    if (keep[i]) r.push_back(a[i] / b[i]);
  }
  return Median(r);
}

// A non-rigid cell: each camera-target pair's own X_p, Z_p deviate from the
// shared ones by 0.3 deg and 3 mm per axis, three times the noise of A.
CellOptions NonRigidCell(uint64_t seed) {
  CellOptions o;
  o.num_cameras = 4;
  o.num_targets = 4;
  o.num_stations = 40;
  o.pair_fraction = 0.6;
  o.weak_pair_fraction = 0.6;
  o.nonrigid = NoiseLevel{0.3 * kRadPerDeg, 0.003};
  o.seed = seed;
  return o;
}

TEST(LabelledPooling, PredictsANonRigidCellBetterThanTheStrictModelAndWeakPairsBetterThanAlone) {
  for (uint64_t seed : {1, 2}) {
    SCOPED_TRACE(seed);
    const HeldOut h = SplitCell(NonRigidCell(seed));
    const LabelledCalibrationReport pooled = CalibrateLabelled(h.train);
    ASSERT_TRUE(pooled.ok()) << pooled.message;
    CalibrateOptions rigid;
    rigid.rigid_cell = true;
    const LabelledCalibrationReport strict = CalibrateLabelled(h.train, rigid);
    ASSERT_TRUE(strict.ok()) << strict.message;
    EXPECT_FALSE(pooled.rigid_cell);
    ASSERT_EQ(pooled.pair_unknowns.size(), pooled.graph.edges.size());
    const PairComparison c = Compare(h, pooled, strict);
    const std::vector<bool> all(c.pooled.size(), true);
    std::vector<bool> strong(c.weak.size());
    for (size_t i = 0; i < c.weak.size(); ++i) strong[i] = !c.weak[i];
    ASSERT_GE(std::count(c.weak.begin(), c.weak.end(), true), 2);
    // The median pair: far better than the strict model, which the
    // deviations bias.
    EXPECT_LT(MedianRatio(c.pooled, c.strict, all), 0.5);
    // Weak pairs (a few degrees of rotation of their own) borrow from the
    // shared unknowns: better than alone. (Over the few weak pairs of a
    // cell the median varies with the compiler's rounding, 0.86 under clang
    // on seed 2: the bound is the claim, not a margin.)
    EXPECT_LT(MedianRatio(c.pooled, c.alone, c.weak), 1.0);
    // Strong pairs end near their own solution: about as good as alone.
    EXPECT_LT(MedianRatio(c.pooled, c.alone, strong), 1.1);
  }
}

TEST(LabelledPooling, TheSpreadsRecoverTheSimulatedNonRigidity) {
  for (uint64_t seed : {1, 3}) {
    SCOPED_TRACE(seed);
    const CellOptions o = NonRigidCell(seed);
    const LabelledCalibrationReport r = CalibrateLabelled(SimulateCell(o).problem);
    ASSERT_TRUE(r.ok()) << r.message;
    EXPECT_GT(r.pooling_rotation_deg, 0.6 * o.nonrigid.rotation_rad * kDegPerRad);
    EXPECT_LT(r.pooling_rotation_deg, 1.5 * o.nonrigid.rotation_rad * kDegPerRad);
    EXPECT_GT(r.pooling_translation, 0.6 * o.nonrigid.translation);
    EXPECT_LT(r.pooling_translation, 1.5 * o.nonrigid.translation);
    // The residuals are those of each pair's own unknowns: at the noise.
    EXPECT_LT(RmsResidual(r.residuals).rotation_deg, 2.5 * o.noise.A.rotation_rad * kDegPerRad * std::sqrt(3.0));
  }
}

// Spreads comparable to each pair's own uncertainty (half the noise of
// one measurement): the deviations' estimation uncertainty must be counted
// (the moments of the modes alone shrink towards 0).
TEST(LabelledPooling, SpreadsNearEachPairsUncertaintyAreNotShrunk) {
  double rotation = 0.0, translation = 0.0;
  const int seeds = 4;
  CellOptions o = NonRigidCell(1);
  o.nonrigid = NoiseLevel{0.05 * kRadPerDeg, 0.0005};
  for (int seed = 1; seed <= seeds; ++seed) {
    o.seed = static_cast<uint64_t>(seed);
    const LabelledCalibrationReport r = CalibrateLabelled(SimulateCell(o).problem);
    ASSERT_TRUE(r.ok()) << r.message;
    rotation += r.pooling_rotation_deg / (o.nonrigid.rotation_rad * kDegPerRad) / seeds;
    translation += r.pooling_translation / o.nonrigid.translation / seeds;
  }
  EXPECT_GT(rotation, 0.8);
  EXPECT_LT(rotation, 1.25);
  EXPECT_GT(translation, 0.8);
  EXPECT_LT(translation, 1.25);
}

TEST(LabelledPooling, WithoutANoiseModelEachPairsNoiseIsEstimated) {
  CellOptions o = NonRigidCell(4);
  o.attach_noise_model = false;
  const LabelledCalibrationReport r = CalibrateLabelled(SimulateCell(o).problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_GT(r.pooling_rotation_deg, 0.5 * o.nonrigid.rotation_rad * kDegPerRad);
  EXPECT_LT(r.pooling_rotation_deg, 2.0 * o.nonrigid.rotation_rad * kDegPerRad);
  EXPECT_GT(r.pooling_translation, 0.5 * o.nonrigid.translation);
  EXPECT_LT(r.pooling_translation, 2.0 * o.nonrigid.translation);
}

TEST(LabelledPooling, ARigidCellHasSmallSpreadsAndTheStrictEstimate) {
  for (uint64_t seed : {1, 2}) {
    SCOPED_TRACE(seed);
    CellOptions o = NonRigidCell(seed);
    o.nonrigid = NoiseLevel{0.0, 0.0};
    const CellSimulation sim = SimulateCell(o);
    const LabelledCalibrationReport pooled = CalibrateLabelled(sim.problem);
    CalibrateOptions rigid;
    rigid.rigid_cell = true;
    const LabelledCalibrationReport strict = CalibrateLabelled(sim.problem, rigid);
    ASSERT_TRUE(pooled.ok()) << pooled.message;
    ASSERT_TRUE(strict.ok()) << strict.message;
    // Far below what the non-rigid cell above gives (0.3 deg, 3 mm), and
    // below the noise of one measurement.
    EXPECT_LT(pooled.pooling_rotation_deg, 0.3 * o.noise.A.rotation_rad * kDegPerRad);
    EXPECT_LT(pooled.pooling_translation, 0.3 * o.noise.A.translation);
    for (size_t k = 0; k < strict.X.size(); ++k) {
      EXPECT_LT(RotationErrorDeg(pooled.X[k], strict.X[k]), 0.5 * strict.X_uncertainty[k].rotation_deg);
      EXPECT_LT(TranslationError(pooled.X[k], strict.X[k]), 0.5 * strict.X_uncertainty[k].translation);
    }
    for (size_t k = 0; k < strict.Z.size(); ++k) {
      EXPECT_LT(RotationErrorDeg(pooled.Z[k], strict.Z[k]), 0.5 * strict.Z_uncertainty[k].rotation_deg);
      EXPECT_LT(TranslationError(pooled.Z[k], strict.Z[k]), 0.5 * strict.Z_uncertainty[k].translation);
    }
  }
}

TEST(LabelledPooling, RigidCellAsksForTheStrictModel) {
  const HeldOut h = SplitCell(NonRigidCell(1));
  CalibrateOptions rigid;
  rigid.rigid_cell = true;
  const LabelledCalibrationReport strict = CalibrateLabelled(h.train, rigid);
  ASSERT_TRUE(strict.ok()) << strict.message;
  EXPECT_TRUE(strict.rigid_cell);
  EXPECT_EQ(strict.pooling_rotation_deg, 0.0);
  EXPECT_EQ(strict.pooling_translation, 0.0);
  EXPECT_TRUE(strict.pair_unknowns.empty());
  // Every residual is that of the shared X and Z.
  ASSERT_EQ(strict.residuals.size(), h.train.pairs.size());
  for (size_t m = 0; m < h.train.pairs.size(); ++m) {
    const LabelledPair& pair = h.train.pairs[m];
    const PairResidual e = PairResiduals({PosePair{pair.A, pair.B}}, strict.X[pair.x], strict.Z[pair.z])[0];
    EXPECT_NEAR(strict.residuals[m].rotation_deg, e.rotation_deg, 1e-12);
  }
  // The pooled default differs on this non-rigid cell: its residuals, under
  // each pair's own unknowns, are smaller.
  const LabelledCalibrationReport pooled = CalibrateLabelled(h.train);
  ASSERT_TRUE(pooled.ok());
  EXPECT_LT(RmsResidual(pooled.residuals).rotation_deg, 0.8 * RmsResidual(strict.residuals).rotation_deg);
}

TEST(LabelledPooling, WithoutAnUnknownInTwoPairsTheStrictModelIsTheAnswer) {
  const Cell cell = MakeCell(1, 1, 8, 0.1, 0.001, 4);
  const LabelledCalibrationReport r = CalibrateLabelled(cell.problem);
  ASSERT_TRUE(r.ok()) << r.message;
  EXPECT_FALSE(r.rigid_cell);
  EXPECT_EQ(r.pooling_rotation_deg, 0.0);
  ASSERT_EQ(r.pair_unknowns.size(), 1u);
  EXPECT_EQ(RotationErrorDeg(r.pair_unknowns[0].X, r.X[0]), 0.0);
  EXPECT_EQ(std::count_if(r.warnings.begin(), r.warnings.end(),
                          [](const std::string& w) {
                            return w.find("no unknown is in two camera-target pairs") != std::string::npos;
                          }),
            1);
}

TEST(LabelledProblem, TyposAreWarnedAndNumberedLabelsAreNot) {
  LabelledProblem p;
  p.x_labels = {"tag_1", "tag_2"};
  p.z_labels = {"camera", "camrea"};
  for (int i = 0; i < 5; ++i) p.pairs.push_back({Rigid3(), Rigid3(), i % 2, 0});
  p.pairs.push_back({Rigid3(), Rigid3(), 0, 1});
  const std::vector<std::string> w = LabelTypoWarnings(p);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("'camrea' (1 measurements) differs by one character from 'camera' (5)"),
            std::string::npos)
      << w[0];
}

TEST(LabelledProblem, PerLabelNoiseOverridesTheDefault) {
  LabelledProblem p;
  p.x_labels = {"tag"};
  p.z_labels = {"cam_0", "cam_1"};
  p.pairs = {{Rigid3(), Rigid3(), 0, 0}, {Rigid3(), Rigid3(), 0, 1}};
  p.noise = NoiseModel{{0.01, 1.0}, {0.0, 0.0}};
  p.per_label["cam_1"].A = NoiseLevel{0.02, 2.0};
  p.per_label["tag"].B = NoiseLevel{0.03, 3.0};
  const NoiseModel n0 = *NoiseOfPair(p, 0), n1 = *NoiseOfPair(p, 1);
  EXPECT_EQ(n0.A.translation, 1.0);
  EXPECT_EQ(n0.B.translation, 3.0);
  EXPECT_EQ(n1.A.translation, 2.0);
  EXPECT_EQ(n1.B.translation, 3.0);
  p.per_label["nobody"].A = NoiseLevel{0.1, 0.1};
  EXPECT_NE(CheckLabelledProblem(p).message.find("'nobody' is not a label"), std::string::npos);
}

}  // namespace
}  // namespace axzb
