// Status codes, and a status with a message, for the error channel of every
// entry point: bad data and bad options come back as one of these with a
// one-line message saying what is wrong and where (JSON-style, 0-based:
// "pairs[3].A"). A broken internal invariant is a bug and may abort.
#ifndef AXZB_CORE_STATUS_H_
#define AXZB_CORE_STATUS_H_

#include <string>
#include <utility>

namespace axzb {

enum class Status {
  kOk,
  kInvalidInput,      // malformed data: unreadable, non-finite, not a rotation, ...
  kInvalidOptions,    // an options struct failed its IsValid check
  kTooFewPairs,       // fewer pairs than the method needs
  kDegenerate,        // the data do not determine X and Z
  kNoConvergence,     // an iterative method did not reach a solution
};

const char* StatusToString(Status status);

// A status with a message; ok() when status is kOk.
struct Check {
  Status status = Status::kOk;
  std::string message;
  bool ok() const { return status == Status::kOk; }
  static Check Ok() { return {}; }
  static Check Fail(Status s, std::string m) { return {s, std::move(m)}; }
};

// A value, or the reason there is none.
template <typename T>
struct StatusOr {
  Check check;
  T value{};
  bool ok() const { return check.ok(); }
};

}  // namespace axzb

#endif  // AXZB_CORE_STATUS_H_
