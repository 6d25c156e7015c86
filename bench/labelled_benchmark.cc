// The joint calibration of several cameras and targets (calibration/
// labelled.h) on simulated cells (simulation/cell.h: a backbone of pairs,
// weak pairs seen only at narrow stations of a few degrees). Measures,
// asserts nothing. Over T seeded cells:
//  - accuracy: the RMS error of every X and Z (rotation in degrees,
//    translation in metres) of the joint ml, against the same unknown
//    estimated from one camera-target pair alone (`Calibrate` with ml on
//    that pair's measurements; of the unknown's pairs, the one with the most
//    measurements), over the unknowns that appear in two or more pairs;
//    pairs that are undetermined alone are counted as failures of the
//    per-pair solve;
//  - consistency: the mean NEES per degree of freedom of the joint result
//    under its own covariance;
//  - speed: the median solve time of the joint problem for a large cell
//    (8 cameras, 16 targets, about 2000 measurements).
//
//   build/bench/axzb_labelled_benchmark [--trials T]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include <Eigen/Cholesky>

#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/labelled.h"
#include "axzb/core/so3.h"
#include "axzb/numerics/statistics.h"
#include "axzb/simulation/cell.h"

namespace {

using axzb::CalibrateLabelled;
using axzb::CellOptions;
using axzb::CellSimulation;
using axzb::Rigid3;

double RotationErrorDeg(const Rigid3& a, const Rigid3& b) {
  return axzb::kDegPerRad * axzb::LogSO3(a.rotation.transpose() * b.rotation).norm();
}

double TranslationError(const Rigid3& a, const Rigid3& b) { return (a.translation - b.translation).norm(); }

struct Errors {
  double rotation2 = 0.0, translation2 = 0.0;
  int count = 0;
  void Add(const Rigid3& estimate, const Rigid3& truth) {
    rotation2 += std::pow(RotationErrorDeg(estimate, truth), 2);
    translation2 += std::pow(TranslationError(estimate, truth), 2);
    ++count;
  }
  double RmsRotation() const { return count ? std::sqrt(rotation2 / count) : NAN; }
  double RmsTranslation() const { return count ? std::sqrt(translation2 / count) : NAN; }
};

// The unknown (x side when is_x) of label index k: its pair with the most
// measurements, solved alone.
bool SolveAlone(const CellSimulation& sim, bool is_x, int k, Rigid3* estimate) {
  const axzb::LabelledProblem& p = sim.problem;
  std::vector<int> counts(is_x ? p.z_labels.size() : p.x_labels.size(), 0);
  for (const axzb::LabelledPair& m : p.pairs) {
    if ((is_x ? m.x : m.z) == k) ++counts[is_x ? m.z : m.x];
  }
  const int other = static_cast<int>(std::max_element(counts.begin(), counts.end()) - counts.begin());
  if (counts[other] < 3) return false;
  const axzb::Problem alone = is_x ? axzb::PairProblem(p, k, other) : axzb::PairProblem(p, other, k);
  const axzb::CalibrationReport r = axzb::Calibrate(alone);
  if (!r.result.ok()) return false;
  *estimate = is_x ? r.result.X : r.result.Z;
  return true;
}

int PairsOf(const CellSimulation& sim, bool is_x, int k) {
  std::vector<bool> seen(is_x ? sim.problem.z_labels.size() : sim.problem.x_labels.size(), false);
  for (const axzb::LabelledPair& m : sim.problem.pairs) {
    if ((is_x ? m.x : m.z) == k) seen[is_x ? m.z : m.x] = true;
  }
  return static_cast<int>(std::count(seen.begin(), seen.end(), true));
}

}  // namespace

int main(int argc, char** argv) {
  int trials = 20;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::string(argv[i]) == "--trials") trials = std::atoi(argv[i + 1]);
  }
  if (trials < 1) {
    std::fprintf(stderr, "axzb_labelled_benchmark: --trials must be at least 1\n");
    return 2;
  }
  std::printf("cell (cameras x targets)  unknowns  joint rot deg  alone rot deg  joint trans m  alone trans m  "
              "alone failed  NEES/dof\n");
  for (const auto& [cameras, targets] : std::vector<std::pair<int, int>>{{3, 2}, {4, 4}, {8, 16}}) {
    Errors joint, alone;
    int shared = 0, failed = 0, nees_count = 0;
    double nees = 0.0;
    for (int t = 1; t <= trials; ++t) {
      CellOptions o;
      o.num_cameras = cameras;
      o.num_targets = targets;
      o.num_stations = 40;
      o.seed = static_cast<uint64_t>(t);
      const CellSimulation sim = axzb::SimulateCell(o);
      const axzb::LabelledCalibrationReport r = CalibrateLabelled(sim.problem);
      if (!r.ok()) continue;
      Eigen::VectorXd e(6 * (r.X.size() + r.Z.size()));
      for (size_t k = 0; k < r.X.size(); ++k) {
        e.segment<3>(6 * k) = axzb::LogSO3(sim.X_true[k].rotation.transpose() * r.X[k].rotation);
        e.segment<3>(6 * k + 3) = r.X[k].translation - sim.X_true[k].translation;
      }
      for (size_t k = 0; k < r.Z.size(); ++k) {
        const size_t o6 = 6 * (r.X.size() + k);
        e.segment<3>(o6) = axzb::LogSO3(sim.Z_true[k].rotation.transpose() * r.Z[k].rotation);
        e.segment<3>(o6 + 3) = r.Z[k].translation - sim.Z_true[k].translation;
      }
      if (r.covariance.rows() == e.size()) {
        nees += e.dot(r.covariance.ldlt().solve(e)) / static_cast<double>(e.size());
        ++nees_count;
      }
      for (bool is_x : {true, false}) {
        const size_t count = is_x ? r.X.size() : r.Z.size();
        for (size_t k = 0; k < count; ++k) {
          if (PairsOf(sim, is_x, static_cast<int>(k)) < 2) continue;
          ++shared;
          const Rigid3& truth = is_x ? sim.X_true[k] : sim.Z_true[k];
          joint.Add(is_x ? r.X[k] : r.Z[k], truth);
          Rigid3 one;
          if (SolveAlone(sim, is_x, static_cast<int>(k), &one)) {
            alone.Add(one, truth);
          } else {
            ++failed;
          }
        }
      }
    }
    std::printf("%2d x %-2d                   %8d  %13.4f  %13.4f  %13.5f  %13.5f  %12d  %8.3f\n", cameras,
                targets, shared, joint.RmsRotation(), alone.RmsRotation(), joint.RmsTranslation(),
                alone.RmsTranslation(), failed, nees_count ? nees / nees_count : NAN);
  }

  // Speed: the joint solve of a large cell.
  CellOptions big;
  big.num_cameras = 8;
  big.num_targets = 16;
  big.num_stations = 40;
  big.seed = 1;
  const CellSimulation large = axzb::SimulateCell(big);
  const int measurements = static_cast<int>(large.problem.pairs.size());
  std::vector<double> seconds;
  for (int run = 0; run < 5; ++run) {
    const axzb::LabelledCalibrationReport r = CalibrateLabelled(large.problem);
    if (r.ok()) seconds.push_back(r.solve_seconds);
  }
  std::printf("joint solve, 8 cameras x 16 targets, %d measurements: median %.3f s over %zu runs\n", measurements,
              seconds.empty() ? NAN : axzb::Median(seconds), seconds.size());
  return 0;
}
