#include "axzb/core/status.h"

namespace axzb {

const char* StatusToString(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kInvalidInput: return "invalid_input";
    case Status::kInvalidOptions: return "invalid_options";
    case Status::kTooFewPairs: return "too_few_pairs";
    case Status::kDegenerate: return "degenerate";
    case Status::kNoConvergence: return "no_convergence";
  }
  return "unknown";
}

}  // namespace axzb
