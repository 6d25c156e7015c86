// Status codes, and the one result convention of every layer.
//
// Bad data and bad options come back as a status with a one-line message
// saying what is wrong and where (JSON-style, 0-based: "pairs[3].A"). A
// broken internal invariant is a bug and may abort.
//
// A function returns either its value or the reason there is none, in one
// line, as absl::StatusOr does it:
//     StatusOr<Problem> Read(...) {
//       if (bad) return Failure(Status::kInvalidInput, "pairs[3].A: ...");
//       return problem;
//     }
// Result structs that carry their own fields beside the status (a solver's
// Solution, the image pipeline's results) derive from Outcome and inherit
// its constructor from a Check, so `return Failure(...)` works for them too.
// A result that has not been computed is not ok (kInvalidInput), in every
// layer; a producer marks success with MarkOk() (or by returning a value).
#ifndef AXZB_CORE_STATUS_H_
#define AXZB_CORE_STATUS_H_

#include <cassert>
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

// A failure with its message: converts to every result type of the library
// (StatusOr<T>, Solution<Summary>, any Outcome).
inline Check Failure(Status status, std::string message) {
  return Check::Fail(status, std::move(message));
}

// The status part of a result struct. Default: not computed (not ok).
struct Outcome {
  Status status = Status::kInvalidInput;
  std::string message;  // one line when not ok; may be empty when ok

  Outcome() = default;
  Outcome(const Check& failure)  // NOLINT: a failure converts to any result
      : status(failure.status), message(failure.message) {}
  bool ok() const { return status == Status::kOk; }
  void MarkOk() { status = Status::kOk; }
  Check check() const { return {status, message}; }
};

// A value, or the reason there is none. Constructible from a value (ok) or
// from a failed Check; there is no empty state.
template <typename T>
struct StatusOr {
  Check check;
  T value{};

  StatusOr(T v) : value(std::move(v)) {}  // NOLINT: a value converts
  StatusOr(Check failure) : check(std::move(failure)) {  // NOLINT: so does a failure
    assert(!check.ok() && "StatusOr from an ok Check has no value");
    if (check.ok()) check = Check::Fail(Status::kInvalidInput, "internal: StatusOr without a value");
  }
  bool ok() const { return check.ok(); }
};

}  // namespace axzb

#endif  // AXZB_CORE_STATUS_H_
