#include "axzb/simulation/cell.h"

#include <map>
#include <set>

#include <gtest/gtest.h>

#include "axzb/core/so3.h"
#include "axzb/simulation/named_options.h"
#include "test_util.h"

namespace axzb {
namespace {

using testing::RotationErrorDeg;
using testing::TranslationError;

TEST(Cell, EyeToHandLabelsAndExactMeasurements) {
  CellOptions options;
  options.num_cameras = 3;
  options.num_targets = 5;
  options.noise = NoiseModel{};
  const CellSimulation sim = SimulateCell(options);
  EXPECT_EQ(sim.problem.x_labels, (std::vector<std::string>{"tag_0", "tag_1", "tag_2", "tag_3", "tag_4"}));
  EXPECT_EQ(sim.problem.z_labels, (std::vector<std::string>{"cam_0", "cam_1", "cam_2"}));
  ASSERT_EQ(sim.X_true.size(), 5u);
  ASSERT_EQ(sim.Z_true.size(), 3u);
  EXPECT_TRUE(CheckLabelledProblem(sim.problem).ok()) << CheckLabelledProblem(sim.problem).message;
  ASSERT_EQ(sim.noise_free.size(), sim.problem.pairs.size());
  ASSERT_EQ(sim.station.size(), sim.problem.pairs.size());
  for (const LabelledPair& p : sim.problem.pairs) {
    // A = camera_from_target = Z B X^-1 exactly without noise.
    const Rigid3 lhs = p.A * sim.X_true[p.x], rhs = sim.Z_true[p.z] * p.B;
    EXPECT_LT(RotationErrorDeg(lhs, rhs), 1e-9);
    EXPECT_LT(TranslationError(lhs, rhs), 1e-9);
  }
  EXPECT_LT(sim.X_true[0].translation.norm(), 0.11);
  EXPECT_GT(sim.Z_true[0].translation.norm(), 1.4);
}

TEST(Cell, EveryUnknownIsConnectedAndSeenThreeTimesPerLink) {
  for (const CellSetup setup : {CellSetup::kEyeToHand, CellSetup::kEyeInHand}) {
    for (const auto& [K, T] : std::vector<std::pair<int, int>>{{1, 1}, {3, 2}, {2, 7}, {8, 16}}) {
      CellOptions options;
      options.setup = setup;
      options.num_cameras = K;
      options.num_targets = T;
      options.num_stations = 12;
      options.pair_fraction = 0.0;  // the backbone alone must connect everything
      const CellSimulation sim = SimulateCell(options);
      const int nx = static_cast<int>(sim.problem.x_labels.size()), nz = static_cast<int>(sim.problem.z_labels.size());
      EXPECT_EQ(nx, setup == CellSetup::kEyeToHand ? T : K);
      std::vector<int> parent(nx + nz);
      for (int i = 0; i < nx + nz; ++i) parent[i] = i;
      const auto find = [&](int i) {
        while (parent[i] != i) i = parent[i];
        return i;
      };
      std::map<std::pair<int, int>, int> count;
      for (const LabelledPair& p : sim.problem.pairs) {
        ++count[{p.x, p.z}];
        parent[find(p.x)] = find(nx + p.z);
      }
      std::set<int> roots;
      for (int i = 0; i < nx + nz; ++i) roots.insert(find(i));
      EXPECT_EQ(roots.size(), 1u) << K << " cameras, " << T << " targets";
      for (const auto& [edge, n] : count) EXPECT_GE(n, 3);
      EXPECT_EQ(count.size(), sim.links.size());
    }
  }
}

TEST(Cell, WeakPairsSeeOnlyNarrowStations) {
  CellOptions options;
  options.num_cameras = 4;
  options.num_targets = 6;
  options.num_stations = 40;
  options.pair_fraction = 1.0;
  options.weak_pair_fraction = 0.5;
  options.noise = NoiseModel{};
  const CellSimulation sim = SimulateCell(options);
  int weak = 0;
  for (const CellSimulation::Link& link : sim.links) {
    if (!link.weak) continue;
    ++weak;
    std::vector<Rigid3> flange;
    for (size_t m = 0; m < sim.problem.pairs.size(); ++m) {
      const LabelledPair& p = sim.problem.pairs[m];
      if (p.x == link.x && p.z == link.z) {
        EXPECT_TRUE(sim.weak[m]);
        flange.push_back(p.B);
      }
    }
    ASSERT_GE(flange.size(), 3u);
    for (const Rigid3& B : flange) EXPECT_LT(RotationErrorDeg(B, flange[0]), 2 * options.weak_spread_deg + 1e-9);
  }
  EXPECT_GT(weak, 3);
}

TEST(Cell, TooFewNarrowStationsMakeNoWeakPair) {
  CellOptions options;
  options.num_cameras = 3;
  options.num_targets = 4;
  options.num_stations = 8;  // 2 narrow stations: a weak pair would have 2 measurements
  options.pair_fraction = 1.0;
  options.weak_pair_fraction = 1.0;
  const CellSimulation sim = SimulateCell(options);
  std::map<std::pair<int, int>, int> count;
  for (const LabelledPair& p : sim.problem.pairs) ++count[{p.x, p.z}];
  EXPECT_EQ(count.size(), 12u);
  for (const auto& [edge, n] : count) EXPECT_GE(n, 3);
  for (const CellSimulation::Link& link : sim.links) EXPECT_FALSE(link.weak);
}

TEST(Cell, ScaleLengthsScalesEveryTranslationAndNoRotation) {
  CellOptions options;
  options.camera_noise_ratio = 2.0;
  const CellSimulation m = SimulateCell(options);
  const CellSimulation mm = ScaleLengths(m, 1000.0);
  ASSERT_EQ(mm.problem.pairs.size(), m.problem.pairs.size());
  for (size_t i = 0; i < m.problem.pairs.size(); ++i) {
    EXPECT_NEAR((mm.problem.pairs[i].B.translation - 1000.0 * m.problem.pairs[i].B.translation).norm(), 0.0, 1e-9);
    EXPECT_EQ(mm.problem.pairs[i].A.rotation, m.problem.pairs[i].A.rotation);
    // The noise-free measurements still satisfy A X = Z B in the new unit.
    const LabelledPair& p = mm.noise_free[i];
    EXPECT_LT(TranslationError(p.A * mm.X_true[p.x], mm.Z_true[p.z] * p.B), 1e-6);
  }
  EXPECT_NEAR(mm.Z_true[1].translation.norm(), 1000.0 * m.Z_true[1].translation.norm(), 1e-9);
  EXPECT_NEAR(mm.problem.noise->B.translation, 1000.0 * m.problem.noise->B.translation, 1e-12);
  EXPECT_EQ(mm.problem.noise->A.rotation_rad, m.problem.noise->A.rotation_rad);
  EXPECT_NEAR(mm.problem.per_label.at("cam_2").A->translation,
              1000.0 * m.problem.per_label.at("cam_2").A->translation, 1e-12);
}

TEST(Cell, SeededPerCameraNoiseAndNonRigidity) {
  CellOptions options;
  options.camera_noise_ratio = 4.0;
  const CellSimulation a = SimulateCell(options), b = SimulateCell(options);
  ASSERT_EQ(a.problem.pairs.size(), b.problem.pairs.size());
  EXPECT_EQ(a.problem.pairs[5].A.translation, b.problem.pairs[5].A.translation);
  // The last camera's A noise is 4 times the first's, attached per label.
  ASSERT_TRUE(a.problem.per_label.count("cam_2"));
  EXPECT_NEAR(a.problem.per_label.at("cam_2").A->translation, 4.0 * options.noise.A.translation, 1e-15);
  EXPECT_NEAR(a.problem.per_label.at("cam_0").A->translation, options.noise.A.translation, 1e-15);
  options.seed = 2;
  EXPECT_NE(SimulateCell(options).problem.pairs[0].A.translation, a.problem.pairs[0].A.translation);

  // A non-rigid cell: the exact measurements disagree with the shared
  // unknowns by about the non-rigidity.
  options.noise = NoiseModel{};
  options.nonrigid = NoiseLevel{0.5 * kRadPerDeg, 0.002};
  const CellSimulation loose = SimulateCell(options);
  double worst = 0.0;
  for (const LabelledPair& p : loose.problem.pairs) {
    worst = std::max(worst, RotationErrorDeg(p.A * loose.X_true[p.x], loose.Z_true[p.z] * p.B));
  }
  EXPECT_GT(worst, 0.2);
  EXPECT_LT(worst, 10.0);
}

TEST(Cell, NamedOptions) {
  NamedSimulationOptions named;
  EXPECT_FALSE(IsCellSimulation(named));
  named.cameras = 2;
  EXPECT_TRUE(IsCellSimulation(named));
  named.noise_case = 2;
  named.translation_sigma = 1.0;  // mm
  const StatusOr<CellOptions> o = ToCellOptions(named);
  ASSERT_TRUE(o.ok()) << o.check.message;
  EXPECT_EQ(o.value.num_cameras, 2);
  EXPECT_EQ(o.value.num_targets, 1);
  EXPECT_DOUBLE_EQ(o.value.noise.A.translation, 0.001);  // metres
  EXPECT_EQ(o.value.noise.B.translation, 0.0);
  named.setup = "eye-on-hand";
  EXPECT_EQ(ToCellOptions(named).check.message, "unknown setup 'eye-on-hand' (known: eye-to-hand, eye-in-hand)");
  named.setup = "eye-in-hand";
  named.visibility = 1.5;
  EXPECT_NE(ToCellOptions(named).check.message.find("must be in [0, 1]"), std::string::npos);
}

}  // namespace
}  // namespace axzb
