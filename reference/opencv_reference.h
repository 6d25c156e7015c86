// OpenCV's calibrateRobotWorldHandEye behind our types, for the agreement
// tests and the benchmarks (never part of the library).
//
// This maps the EQUATION, not OpenCV's frame names. OpenCV's code solves
// A' X' = Z' B' for whatever A', B' it is given as (R_world2cam, t_world2cam)
// and (R_base2gripper, t_base2gripper), and returns X' as base2world and Z'
// as gripper2cam. We give it our A_i = world_from_camera and
// B_i = base_from_flange (problem.h) unchanged, so it solves A_i X = Z B_i
// as written: our X (camera_from_flange) comes back as "base2world" and our
// Z (world_from_base) as "gripper2cam", whatever the names say. Shah's and
// Li's algorithms are defined on that equation, and `shah` and `li` apply
// them to it. Following the names instead (handing it A_i^-1, B_i^-1) would
// solve the inverted equation, whose translations -R_A^T t_A carry rotation
// noise times |t_A|: several to tens of times further from the Cramer-Rao
// bound (shah.h, li.h). A user holding data in OpenCV's convention
// (camera_from_world, flange_from_base) converts them to ours with
// --invert-A / --invert-B first.
#ifndef AXZB_REFERENCE_OPENCV_REFERENCE_H_
#define AXZB_REFERENCE_OPENCV_REFERENCE_H_

#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"

namespace axzb::reference {

enum class OpenCvMethod { kShah, kLi };

struct OpenCvResult {
  Rigid3 X;  // "base2world": our X, camera_from_flange
  Rigid3 Z;  // "gripper2cam": our Z, world_from_base
};

// Inputs converted once to OpenCV's types (so that benchmarks time the
// solve, not the conversion).
class OpenCvProblem {
 public:
  explicit OpenCvProblem(const std::vector<PosePair>& pairs);
  ~OpenCvProblem();
  OpenCvProblem(const OpenCvProblem&) = delete;
  OpenCvProblem& operator=(const OpenCvProblem&) = delete;

  OpenCvResult Solve(OpenCvMethod method) const;

 private:
  struct Impl;
  Impl* impl_;
};

// One-shot convenience: convert and solve.
OpenCvResult SolveWithOpenCv(const std::vector<PosePair>& pairs, OpenCvMethod method);

}  // namespace axzb::reference

#endif  // AXZB_REFERENCE_OPENCV_REFERENCE_H_
