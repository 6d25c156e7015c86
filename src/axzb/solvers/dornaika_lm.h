// `dornaika-lm`: the nonlinear solution of Dornaika and Horaud (1998),
// the paper's baseline [8b] (docs/paper.md section 4), started from `zhuang` as in
// the paper's comparison.
//
// Paper: F. Dornaika, R. Horaud, "Simultaneous robot-world and hand-eye
// calibration", IEEE Trans. Robotics and Automation 14(4), 617-622, 1998.
// Their A X = Z B is A_i X = Z B_i of problem.h letter for letter (see
// dornaika.h).
//
// Minimizes over (R_X, t_X, R_Z, t_Z), with Levenberg-Marquardt (Ceres
// Solver, automatic derivatives, dense QR),
//     f = sum_i ||R_Ai R_X - R_Z R_Bi||_F^2
//       + lambda sum_i ||R_Ai t_X + t_Ai - R_Z t_Bi - t_Z||^2          (D1)
// i.e. equations (3) and (4) of docs/paper.md in the Frobenius and Euclidean
// norms, 9 + 3 residuals a pair. The rotation constraint: the paper adds
// penalty terms that keep R_X and R_Z orthonormal; we parametrize both
// rotations by unit quaternions on ceres::EigenQuaternionManifold, which
// satisfies the constraint exactly at every iterate, so the penalties are
// identically zero and left out. Results are proper rotations by
// construction (no SO(3) projection).
//
// Units: lambda weighs squared lengths against the unitless rotation
// entries, so it has the unit 1 / length^2 and the minimizer of (D1)
// depends on the length unit: the default lambda = 1, the paper's equal
// weighting, makes translations dominate in mm and rotations in m. To get
// the same answer in another unit, scale lambda by the square of the
// conversion (mm -> m: lambda * 1e6). On data in mm the default is within
// the broad range where the accuracy barely depends on lambda; the same
// default on data in metres weighs translations a million times less and is
// clearly worse (dornaika_lm_test.cc).
//
// Start: `zhuang`. When it fails on its own singularity (a rotation angle of
// pi in some A_i or in Z) on otherwise valid data, the start is the
// `dornaika` closed form instead, with a warning. The result is never worse
// in f than its start: if the minimizer does not improve it, the start is
// returned.
//
// Minimum data: 3 pairs whose relative rotations are about at least two axes
// (CheckObservable). On exact data the start is exact and stays so.
#ifndef AXZB_SOLVERS_DORNAIKA_LM_H_
#define AXZB_SOLVERS_DORNAIKA_LM_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/solvers/dornaika.h"
#include "axzb/solvers/solution.h"
#include "axzb/solvers/zhuang.h"

namespace axzb {

struct DornaikaLmOptions {
  // lambda of (D1), in 1 / (data length unit)^2; > 0.
  double translation_weight = 1.0;
  // Levenberg-Marquardt iterations at most; on reaching it the best iterate
  // so far is returned with a warning.
  int max_iterations = 100;
  // Stop when the relative decrease of f in a step is below this (Ceres'
  // function_tolerance); tight, so that the result is the minimizer to
  // rounding and does not depend on the order of the pairs.
  double function_tolerance = 1e-15;
  ZhuangOptions zhuang;      // the start
  DornaikaOptions dornaika;  // the start when zhuang hits its singularity
  // zhuang.observability_tolerance_rad is passed to CheckObservable.

  bool IsValid(std::string* error) const;
};

// f of (D1) at (X, Z), with lambda = translation_weight.
double DornaikaLmCost(const std::vector<PosePair>& pairs, const Rigid3& X, const Rigid3& Z,
                      double translation_weight);

struct DornaikaLmSummary {
  double initial_cost = 0.0;  // f of (D1) at the start
  double final_cost = 0.0;    // and at the result
  int iterations = 0;         // Levenberg-Marquardt steps tried
  double translation_weight = 0.0;  // lambda
  std::vector<SummaryField> Fields() const;
};

Solution<DornaikaLmSummary> SolveDornaikaLm(const Problem& problem,
                                            const DornaikaLmOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_DORNAIKA_LM_H_
