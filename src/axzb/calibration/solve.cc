#include "axzb/calibration/solve.h"

#include <cstdlib>

#include "axzb/calibration/internal/dispatch.h"
#include "axzb/core/validate.h"
#include "axzb/solvers/internal/cores.h"

namespace axzb {

bool SolverOptions::IsValid(std::string* error) const {
  return kronecker.IsValid(error) && kronecker_paper.IsValid(error) && zhuang.IsValid(error) &&
         dornaika.IsValid(error) && dornaika_lm.IsValid(error) && ml.IsValid(error) &&
         mpso.IsValid(error) && shah.IsValid(error) && li.IsValid(error);
}

double internal::ObservabilityTolerance(Method method, const SolverOptions& o) {
  switch (method) {
    case Method::kKronecker: return o.kronecker.observability_tolerance_rad;
    case Method::kKroneckerPaper: return o.kronecker_paper.observability_tolerance_rad;
    case Method::kZhuang: return o.zhuang.observability_tolerance_rad;
    case Method::kDornaika: return o.dornaika.observability_tolerance_rad;
    case Method::kDornaikaLm: return o.dornaika_lm.zhuang.observability_tolerance_rad;
    case Method::kMl: return o.ml.start.observability_tolerance_rad;
    case Method::kMpso: return o.mpso.observability_tolerance_rad;
    case Method::kShah: return o.shah.observability_tolerance_rad;
    case Method::kLi: return o.li.observability_tolerance_rad;
  }
  std::abort();  // a Method without a case is a bug
}

CalibrationResult internal::SolveCore(Method method, const Problem& p, const SolverOptions& o) {
  switch (method) {
    case Method::kKronecker: return KroneckerCore(p, o.kronecker);
    case Method::kKroneckerPaper: return KroneckerPaperCore(p, o.kronecker_paper);
    case Method::kZhuang: return ZhuangCore(p, o.zhuang);
    case Method::kDornaika: return DornaikaCore(p, o.dornaika);
    case Method::kDornaikaLm: return DornaikaLmCore(p, o.dornaika_lm);
    case Method::kMl: return MlCore(p, o.ml);
    case Method::kMpso: return MpsoCore(p, o.mpso);
    case Method::kShah: return ShahCore(p, o.shah);
    case Method::kLi: return LiCore(p, o.li);
  }
  std::abort();  // a Method without a case is a bug
}

CalibrationResult Solve(Method method, const Problem& problem, const SolverOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  const Check check = CheckProblem(problem, GetMethodInfo(method).min_pairs,
                                   internal::ObservabilityTolerance(method, options));
  if (!check.ok()) return check;
  return internal::SolveCore(method, problem, options);
}

}  // namespace axzb
