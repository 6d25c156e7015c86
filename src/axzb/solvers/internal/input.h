// The input check of a solver's public entry point: its options, then the
// problem against the method table's minimum number of pairs and the
// solver's observability tolerance (CheckProblem). Run once; the cores
// (cores.h) trust their input.
#ifndef AXZB_SOLVERS_INTERNAL_INPUT_H_
#define AXZB_SOLVERS_INTERNAL_INPUT_H_

#include <string>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"
#include "axzb/core/validate.h"
#include "axzb/solvers/method.h"

namespace axzb::internal {

template <typename Options>
Check CheckSolverInput(Method method, const Problem& problem, const Options& options,
                       double observability_tolerance_rad) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  return CheckProblem(problem, GetMethodInfo(method).min_pairs, observability_tolerance_rad);
}

}  // namespace axzb::internal

#endif  // AXZB_SOLVERS_INTERNAL_INPUT_H_
