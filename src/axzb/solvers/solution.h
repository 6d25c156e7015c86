// What every solver returns: a status with a message, X and Z, the solver's
// own typed summary (Ceres's Solver::Summary is the model: what it did, in
// named fields), warnings, and an uncertainty where the method gives one.
// When the status is not kOk, X and Z are meaningless (status.h).
#ifndef AXZB_SOLVERS_SOLUTION_H_
#define AXZB_SOLVERS_SOLUTION_H_

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/model/uncertainty.h"

namespace axzb {

// One number of a summary by its snake_case name: how summaries are written
// out (the JSON key `info`, the Python dictionary); the struct's fields are
// the API.
struct SummaryField {
  const char* name;
  double value;
};

template <typename Summary>
struct Solution : Outcome {
  using Outcome::Outcome;  // `return Failure(status, message);`

  Rigid3 X;  // camera_from_flange (problem.h)
  Rigid3 Z;  // world_from_base

  Summary summary;
  // Plain-words warnings about weak data or a doubtful result.
  std::vector<std::string> warnings;
  // Methods that estimate it (ml).
  std::optional<Uncertainty> uncertainty;
};

}  // namespace axzb

#endif  // AXZB_SOLVERS_SOLUTION_H_
