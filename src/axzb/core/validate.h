// Input validation, run once at every public entry point (a solver's
// SolveX, Calibrate, the uncertainty, the diagnostics, the readers); what
// they call trusts its input.
//
// Messages name the offending item JSON-style, 0-based: "pairs[3].A".
#ifndef AXZB_CORE_VALIDATE_H_
#define AXZB_CORE_VALIDATE_H_

#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/status.h"

namespace axzb {

// A rotation block is accepted when ||R^T R - I||_F <= this and det R > 0.
// Lenient enough for poses printed with 4-5 significant digits, strict
// enough to reject scaled, sheared, reflected or transposed-with-garbage
// matrices. Accepted blocks are used as given by the solvers; Calibrate()
// first snaps them onto SO(3) (see calibrate.h).
constexpr double kRotationTolerance = 1e-3;

// A 4x4 homogeneous matrix: finite, bottom row exactly 0 0 0 1 (to 1e-12),
// rotation block a rotation per kRotationTolerance. `where` names it in the
// message ("pairs[3].A").
Check CheckHomogeneous(const Eigen::Matrix4d& m, const std::string& where);

// One rigid transform: finite, rotation within kRotationTolerance.
Check CheckRigid(const Rigid3& t, const std::string& where);

// Every pair valid, and at least `min_pairs` of them.
Check CheckPairs(const std::vector<PosePair>& pairs, int min_pairs);

// A noise model: finite, non-negative.
Check CheckNoise(const NoiseModel& noise);

// The observability of X and Z from the rotations (docs/paper.md section 2):
// with the relative rotations R_B0^T R_Bi (and likewise for A), the data
// determine X and Z only if their rotation vectors span at least two
// directions. Fails with kDegenerate, in words, when all pairs have the same
// rotation (pure translations) or all relative rotations are about one axis
// (to `tolerance_rad` in the second singular value of the stacked rotation
// vectors).
Check CheckObservable(const std::vector<PosePair>& pairs,
                      double tolerance_rad = 1e-7);

// A problem a solver may be given: CheckPairs(min_pairs), the noise model
// (if any) CheckNoise, then CheckObservable(tolerance_rad).
Check CheckProblem(const Problem& problem, int min_pairs, double observability_tolerance_rad);

// Singular values (descending) of the 3 x (n-1) matrix of rotation vectors
// Log(R_B0^T R_Bi), i = 1..n-1; zeros for fewer than 2 pairs. The spread of
// the motion: the second one measures how far the data are from rotating
// about a single axis.
Eigen::Vector3d RelativeRotationSpread(const std::vector<PosePair>& pairs,
                                       bool use_A);

}  // namespace axzb

#endif  // AXZB_CORE_VALIDATE_H_
