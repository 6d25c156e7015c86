// The one dispatcher: any method of the method table (solvers/method.h) by
// its enum, with the options of every solver composed in one struct.
#ifndef AXZB_CALIBRATION_SOLVE_H_
#define AXZB_CALIBRATION_SOLVE_H_

#include <string>

#include "axzb/calibration/result.h"
#include "axzb/core/problem.h"
#include "axzb/solvers/method.h"

namespace axzb {

// Options of every solver, composed (never inherited); each solver reads its
// own member.
struct SolverOptions {
  KroneckerOptions kronecker;
  KroneckerPaperOptions kronecker_paper;
  ZhuangOptions zhuang;
  DornaikaOptions dornaika;
  DornaikaLmOptions dornaika_lm;
  MlOptions ml;
  MpsoOptions mpso;
  ShahOptions shah;
  LiOptions li;
  bool IsValid(std::string* error) const;
};

// Runs `method` on `problem`: validates the options (all of them) and the
// problem once (the method's minimum of pairs, the noise model, the motion),
// then the method's core. No post-processing; see Calibrate() in
// calibrate.h for the full path.
CalibrationResult Solve(Method method, const Problem& problem, const SolverOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CALIBRATION_SOLVE_H_
