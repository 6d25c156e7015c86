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
struct Solution {
  Status status = Status::kInvalidInput;
  std::string message;  // empty when kOk and nothing to say

  Rigid3 X;  // camera_from_flange (problem.h)
  Rigid3 Z;  // world_from_base

  Summary summary;
  // Plain-words warnings about weak data or a doubtful result.
  std::vector<std::string> warnings;
  // Methods that estimate it (ml).
  std::optional<Uncertainty> uncertainty;

  bool ok() const { return status == Status::kOk; }
};

// A failed solve of any kind: `return Failure(status, message);` converts
// to the function's result type.
struct Failed {
  Status status;
  std::string message;
  template <typename Summary>
  operator Solution<Summary>() const {
    Solution<Summary> s;
    s.status = status;
    s.message = message;
    return s;
  }
};

inline Failed Failure(Status status, std::string message) { return {status, std::move(message)}; }
inline Failed Failure(const Check& check) { return {check.status, check.message}; }

}  // namespace axzb

#endif  // AXZB_SOLVERS_SOLUTION_H_
