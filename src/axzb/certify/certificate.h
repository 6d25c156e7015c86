// Certificate of global optimality for the chordal cost of A_i X = Z B_i
// (docs/formats.md, "The certificate"):
//
//   C(X, Z) = sum_i w_R ||R_Ai R_X - R_Z R_Bi||_F^2
//                 + w_t ||R_Ai t_X + t_Ai - R_Z t_Bi - t_Z||^2,            (C)
//   w_R = 1 / (s_rA^2 + s_rB^2),   w_t = 1 / (s_tA^2 + s_tB^2),
//
// s_r the rotation deviations of the noise model in radians, s_t the
// translation deviations (problem.h). What is certified is the global
// minimum of C over all rigid X and Z: not of `ml`'s likelihood, whose
// minimizer is near but not at C's. A certificate says that no rigid X, Z
// has a lower C than the returned pair (up to the relative gap), so a local
// method did not stop in a wrong basin of C.
//
// Several unknowns. The core works on K_x X-rotations and K_z Z-rotations,
// each term of (C) naming its X and its Z and carrying its own weights
// (ChordalProblem): the sum over all terms, minimized over all unknowns
// together (Wise et al. 2025). The single X and Z of a Problem is the case
// K_x = K_z = 1 with the weights of its noise model (Certify).
//
// Method (Giamou et al. 2019; Wise et al. 2025):
//  1. The translations enter (C) linearly: for fixed rotations the minimum
//     over them is a linear least-squares problem, eliminated in closed form
//     (a Schur complement), leaving
//         min over t of C = r^T Q r,  r = [vec R_1; ...; vec R_K; 1],
//     vec row-major (numerics/vec.h), K = K_x + K_z.
//  2. The rotations are a QCQP in r: for every R_k the orthogonality of its
//     columns (R^T R = I h^2) and of its rows (R R^T = I h^2, redundant) and
//     the handedness of its columns (c_a x c_b = c_c h, a b c cyclic, which
//     excludes reflections), with the homogenizing entry h^2 = 1: 20
//     independent constraints per rotation and one more (the trace of the
//     row constraints repeats that of the columns and is left out).
//  3. The Lagrangian dual: for any multipliers lambda, S(lambda) = Q -
//     sum_c lambda_c A_c, and for every feasible r,
//         r^T Q r = lambda_h + r^T S r >= lambda_h + lambda_min(S) ||r||^2,
//     with ||r||^2 = 3K + 1 on the feasible set. So
//         lower_bound = lambda_h + min(0, lambda_min(S)) (3K + 1) - e,
//     e an allowance for the rounding of Q, S and the eigenvalue (all three
//     in extended precision, long double, so that precise data, whose C
//     has a curvature many orders above its minimum, can be resolved), is a
//     proven bound whatever lambda is: a slightly negative eigenvalue
//     loosens the bound, it never makes a false certificate (Rosen et al.,
//     SE-Sync, 2019, for this check by the minimum eigenvalue).
//  4. Fast path: the candidate's rotations are refined to a local minimum of
//     r^T Q r (Riemannian Newton on SO(3)^K); the multipliers solve the
//     first-order conditions S(lambda) r* = 0, an affine family lambda_0 +
//     N mu because the constraints are redundant; the member that maximizes
//     the smallest eigenvalue of S on the complement of r* (a small SDP over
//     mu, numerics/sdp.h) gives the bound of 3.
//  5. Slow path, when the fast path does not certify: the semidefinite
//     relaxation min <Q, Y> s.t. <A_c, Y> = 0, Y_hh = 1, Y PSD (Shor's, with
//     the redundant constraints; Heller et al. 2014 for LMI relaxations of
//     hand-eye calibration) is solved by the interior-point method of
//     numerics/sdp.h; its dual multipliers give a bound by 3 directly. Its
//     solution is rounded: the leading eigenvector of Y, scaled to h = 1,
//     each 3 x 3 block projected onto SO(3) (ProjectToSO3: SVD, det +1);
//     refined as in 4 and certified as in 4. The best of the two candidates
//     is returned with the best of the bounds. A relaxation that is not
//     tight leaves a gap: certified is false and the gap says how far.
//     C is a sum of squares, so the bound is at least 0.
//  6. certified = objective - lower_bound <= relative_gap max(1, |objective|)
//     (docs/formats.md: relative_gap = 1e-6).
// The SDP solver is the library's own (numerics/sdp.h: HKM primal-dual
// interior point with Mehrotra's corrector, as CSDP): the problems are small
// (9K + 1 rows, 20K + 1 sparse constraints), it needs no library beyond
// Eigen and no process; the tests check it against Debian's CSDP.
//
// Citations:
//  - M. Giamou, Z. Ma, V. Peretroukhin, J. Kelly, "Certifiably globally
//    optimal extrinsic calibration from per-sensor egomotion", IEEE RA-L 4(2),
//    2019.
//  - E. Wise, P. Kaveti, Q. Chen, W. Wang, H. Singh, J. Kelly, D. M. Rosen,
//    M. Giamou, "A certifiably correct algorithm for generalized robot-world
//    and hand-eye calibration", IJRR, 2025.
//  - D. M. Rosen, L. Carlone, A. S. Bandeira, J. J. Leonard, "SE-Sync: a
//    certifiably correct algorithm for synchronization over the special
//    Euclidean group", IJRR 38(2-3), 2019.
//  - J. Heller, D. Henrion, T. Pajdla, "Hand-eye and robot-world calibration
//    by global polynomial optimization", ICRA 2014.
//
// Units: w_t carries the length unit (1 / length^2), so C, the bound and
// the certificate do not depend on it.
#ifndef AXZB_CERTIFY_CERTIFICATE_H_
#define AXZB_CERTIFY_CERTIFICATE_H_

#include <string>
#include <vector>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"

namespace axzb {

// Fewer pairs than this do not determine X and Z (validate.h's observability
// needs relative rotations about two axes).
constexpr int kCertifyMinPairs = 3;

struct CertifyOptions {
  // certified when objective - lower_bound <= relative_gap max(1, |objective|).
  double relative_gap = 1e-6;
  // Riemannian Newton steps refining a candidate to a local minimum of C
  // before its multipliers are computed (0: certify the candidate as given;
  // a candidate that is not stationary then gets a loose bound).
  int refine_iterations = 100;
  // Choose the multipliers that maximize the smallest eigenvalue (step 4);
  // false: the least-norm solution of S(lambda) r* = 0 alone.
  bool optimize_multipliers = true;
  // Solve the SDP relaxation when the candidate is not certified (step 5);
  // false: certify the given candidate only (a local minimum that is not
  // global then comes back with certified false).
  bool solve_relaxation = true;
  // The interior-point method of the relaxation and of the multipliers.
  int sdp_iterations = 100;
  double sdp_tolerance = 1e-10;

  bool IsValid(std::string* error) const;
};

// Which candidate the returned X, Z come from.
enum class CertificateSource {
  kCandidate,   // the given X, Z, refined locally (fast path)
  kRelaxation,  // the rounded solution of the SDP relaxation, refined
};
const char* CertificateSourceToString(CertificateSource source);  // "candidate", "relaxation"

// What the certificate did, beyond its verdict.
struct CertificateDetails {
  CertificateSource source = CertificateSource::kCandidate;
  // C at the given candidate (before refinement) and at its local minimum.
  double candidate_objective = 0.0;
  double refined_objective = 0.0;
  int refine_iterations = 0;
  // The fast path's bound at the refined candidate and the smallest
  // eigenvalue of its certificate matrix S (in units of C).
  double fast_lower_bound = 0.0;
  double fast_min_eigenvalue = 0.0;
  bool fast_certified = false;
  // Interior-point iterations choosing the multipliers (0: the least-norm
  // ones certified, or optimize_multipliers is off).
  int multiplier_iterations = 0;
  // The slow path: whether it ran, its bound (the relaxation's dual) and
  // its interior-point iterations.
  bool relaxation_solved = false;
  double relaxation_lower_bound = 0.0;
  int relaxation_iterations = 0;
};

// A term of (C) between X_x and Z_z with its own weights (w_R, w_t > 0):
// A X_x = Z_z B.
struct ChordalTerm {
  Rigid3 A;
  Rigid3 B;
  int x = 0;  // index of the X, in [0, num_x)
  int z = 0;  // index of the Z, in [0, num_z)
  double rotation_weight = 1.0;     // w_R
  double translation_weight = 1.0;  // w_t, 1 / length^2
};

// (C) over num_x X's and num_z Z's: every index used by some term.
struct ChordalProblem {
  int num_x = 1;
  int num_z = 1;
  std::vector<ChordalTerm> terms;
};

struct ChordalCertificate {
  bool certified = false;
  double objective = 0.0;    // C at X, Z
  double lower_bound = 0.0;  // proven: C >= lower_bound for all rigid X, Z
  std::vector<Rigid3> X;     // num_x, the minimizer certified (or the best found)
  std::vector<Rigid3> Z;     // num_z
  double seconds = 0.0;      // wall time of the certificate
  CertificateDetails details;
  double gap() const { return objective - lower_bound; }
};

// The certificate of (C) for a Problem's single X and Z, with the weights it
// used.
struct Certificate {
  bool certified = false;
  double objective = 0.0;
  double lower_bound = 0.0;
  Rigid3 X;  // camera_from_flange: the minimizer certified (or the best found)
  Rigid3 Z;  // world_from_base
  double seconds = 0.0;
  CertificateDetails details;
  // w_R, w_t of (C), and whether the noise behind them was estimated.
  double rotation_weight = 0.0;
  double translation_weight = 0.0;
  bool noise_estimated = false;
  double gap() const { return objective - lower_bound; }
};

// The weights of (C) for a problem: from its noise model (GivenNoise,
// model/noise.h) or, without one, from the noise `ml` would estimate at
// (X, Z) (EstimateNoise), zero levels floored (FloorNoise).
struct ChordalWeights {
  double rotation = 0.0;     // w_R
  double translation = 0.0;  // w_t
  bool estimated = false;
};
ChordalWeights ChordalWeightsOf(const Problem& problem, const Rigid3& X, const Rigid3& Z);

// (C) at given rigid X's and Z's (any translations; no minimization).
double ChordalObjective(const ChordalProblem& problem, const std::vector<Rigid3>& X,
                        const std::vector<Rigid3>& Z);

// Certifies (C) for `problem`'s single X and Z, starting from the candidate
// (X0, Z0) (a method's answer): fast path at the candidate, then the
// relaxation if needed (options). Validates the problem (kCertifyMinPairs,
// rotations, noise, observability), the candidate and the options.
StatusOr<Certificate> Certify(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                              const CertifyOptions& options = {});

// The given candidate alone, without a search: Certify with
// solve_relaxation false (the candidate is still refined to the local
// minimum of C it lies in, unless options.refine_iterations is 0).
StatusOr<Certificate> CertifyCandidate(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                       CertifyOptions options = {});

// The same over several unknowns: X0 (num_x) and Z0 (num_z) the candidate.
// Validates the terms (indices in range, every unknown used, finite
// positive weights, rigid A, B) and the candidate.
StatusOr<ChordalCertificate> CertifyChordal(const ChordalProblem& problem,
                                            const std::vector<Rigid3>& X0,
                                            const std::vector<Rigid3>& Z0,
                                            const CertifyOptions& options = {});

}  // namespace axzb

#endif  // AXZB_CERTIFY_CERTIFICATE_H_
