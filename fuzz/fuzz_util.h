// Checks shared by the fuzz harnesses: a broken one aborts with a message,
// which libFuzzer reports as a crash and saves the input.
#ifndef AXZB_FUZZ_FUZZ_UTIL_H_
#define AXZB_FUZZ_FUZZ_UTIL_H_

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "axzb/core/rigid3.h"

namespace axzb::fuzz {

inline void Require(bool condition, const std::string& what) {
  if (condition) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what.c_str());
  std::abort();
}

// docs/formats.md: a proper rigid transform, rotation orthonormal with det +1
// to 1e-9, everything finite.
inline bool IsProperRigid(const Rigid3& t) {
  const Eigen::Matrix3d& R = t.rotation;
  return R.allFinite() && t.translation.allFinite() &&
         (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() <= 1e-9 &&
         std::abs(R.determinant() - 1.0) <= 1e-9;
}

// docs/formats.md: errors are a one-line message that says what is wrong.
inline void RequireOneLineMessage(const std::string& message) {
  Require(!message.empty(), "error without a message");
  Require(message.find('\n') == std::string::npos,
          "error message spans several lines: " + message);
}

}  // namespace axzb::fuzz

#endif  // AXZB_FUZZ_FUZZ_UTIL_H_
