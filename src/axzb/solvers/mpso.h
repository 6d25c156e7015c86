// `mpso`: the paper's algorithm 2, particle swarm optimization with mutation
// (SPEC.md section 3), for A_i X = Z B_i (problem.h). Needs n >= 3 pairs
// whose relative rotations are about at least two axes, and a search range
// per parameter; no initial guess, none taken from any other method.
//
// Parameters (d = 14, as in the paper): x = [q_X, q_Z, t_X, t_Z], q_X, q_Z
// quaternions (w, x, y, z) of R_X, R_Z with every component searched in
// [-1, 1], t_X, t_Z in boxes (below), in the data's length unit.
//
// Fitness, minimized: equation (16) with its typo fixed (the paper prints
// R_Bi R_Z; equation (3) gives R_Z R_Bi):
//   f = mu1 sum_i ||R_Ai R_X - R_Z R_Bi||_F^2
//     + mu2 sum_i ||R_Ai t_X + t_Ai - R_Z t_Bi - t_Z||^2
//     + mu3 ||R_X R_X^T - I||_F^2 + mu4 ||R_Z R_Z^T - I||_F^2          (16)
//  - Quaternions are normalized inside f, R_X = R(q_X / |q_X|), so the
//    penalties vanish (the default). With normalize_quaternions = false,
//    R(q) is the homogeneous quadratic form of q (= |q|^2 R(q / |q|)), whose
//    R R^T - I = (|q|^4 - 1) I, and the penalties mu3 = mu4 =
//    penalty_weight * n * mu1 pull |q| to 1: the paper's variant. The
//    result is normalized either way.
//  - Weights, from the data, so that f is dimensionless (the same number in
//    mm or in m). With a noise model (not all zero): the expected squared
//    residual of one entry of a rotation row and of a translation row,
//      s_r^2 = 2/3 (sr_A^2 + sr_B^2),
//      s_t^2 = st_A^2 + st_B^2 + 2/3 sr_A^2 |t_X|^2
//    (sr rotation deviations in radians, st translation deviations), and
//    mu1 = 1 / s_r^2, mu2 = 1 / s_t^2: f is the chi-square of the residuals,
//    about 12 n at the optimum. The balance length s_t / s_r is clamped to
//    [1e-3, 1e3] L0 (L0 below), which also covers a zero s_r or s_t.
//    |t_X| is taken at the centre of the t_X box during the swarm (0 for the
//    default box) and at the polished estimate during the polish. Without a
//    model: mu1 = 1, mu2 = 1 / L0^2, L0 = CharacteristicLength (problem.h),
//    the RMS translation norm, so that a rotation error d of Z weighs alike
//    in both terms (~d in a rotation row, ~d |t_B| ~ d L0 in a translation
//    row). Ranges follow the data too (below) and the swarm works on
//    coordinates relative to them, so the search and its result do not
//    depend on the length unit (to rounding), except with kAbsolute
//    mutation.
//
// Ranges: quaternion components in [-1, 1]. Translations: the boxes
// range_tX, range_tZ when given; by default the cubes [-T_X, T_X]^3,
// [-T_Z, T_Z]^3 from a bound the data alone give. For stations i, j the
// relative motions satisfy A_j^-1 A_i X = X B_j^-1 B_i, whose translation
// part is (I - R_Aj^T R_Ai) t_X = t' - R_X t'' with |t'| = |t_Ai - t_Aj|,
// |t''| = |t_Bi - t_Bj|. Summing the squares over all ordered pairs (i, j):
//      |t_X|^2 <= 2 n (V_A + V_B) / (n^2 - s1^2),
// V = sum_i |t_i - mean(t)|^2 over the translations of A (of B), s1 the
// largest singular value of sum_i R_Ai (or of sum_i R_Bi if larger).
// Likewise A_j A_i^-1 Z = Z B_j B_i^-1 bounds |t_Z| with R_Ai^T t_Ai and
// R_Bi^T t_Bi in place of t_Ai, t_Bi. O(n), independent of the pair order,
// proportional to the length unit, rigorous on exact data, and loose enough
// to leave room for noise: on the paper's data T_X ~ 20 |t_X| (1400 mm),
// T_Z ~ 2 |t_Z| (2000 mm).
//
// Swarm, equations (12)-(14), on coordinates normalized to their ranges:
// a parameter with range [lo, hi] is x = c + h u, c = (lo + hi) / 2,
// h = (hi - lo) / 2, and the particles move in u in [-1, 1]^14:
//   v_j(k+1) = w v_j(k) + c1 r1 (p_j - u_j(k)) + c2 r2 (G - u_j(k))   (12)
//   u_j(k+1) = u_j(k) + v_j(k+1)                                      (13)
//   w = w_max - (w_max - w_min) k / iter_max                          (14)
// with r1, r2 uniform on [0, 1) per coordinate, c1 = c2 = 2, each velocity
// coordinate clamped to [-v_max, v_max], v_max = velocity_clamp (sigma of
// the paper, v_max = sigma x_max: sigma times the half range). A coordinate
// leaving [-1, 1] stops at the wall with its velocity zeroed, so every
// position is inside the ranges. (13) is as SPEC.md reads it; the paper
// prints v_j(k).
// Mutation, equation (15) as SPEC.md reads it: after each move, each
// coordinate is, with probability mutation_probability (default 1/d),
// replaced by itself plus a Gaussian of variance 1/k, k = 1, 2, ... the
// iteration. The variance is taken relative to the coordinate's range (in
// units of its half range h): a variance of 1/k in millimetres and in
// quaternion units is not the same thing, and the paper's literal reading
// (MpsoMutationScale::kAbsolute: 1/k in the parameter's own unit) mutates
// translations by about 1 length unit whatever their range, which makes the
// search depend on the unit.
// Update order: every particle is evaluated, then every p_j and G are
// updated (ties go to the lower particle index), then every particle moves:
// the common synchronous form (the paper's pseudocode updates G inside the
// particle loop).
//
// Swarms: num_swarms independent swarms of swarm_size particles run side by
// side (each exactly the above, with its own G; restarts, not in the
// paper), and the answer is the best of their polished G. On the paper's
// noise-free data (data-scale weights) one swarm, polished, ends in another
// minimum (R_X and R_Z both about 180 degrees off) in 20-30 % of runs, a
// rate that shrinks only slowly with the swarm's size and hardly with its
// length (20 x 100: 24 %, 40 x 600: 21 %, 150 x 300: 11 %) and that is
// independent from seed to seed; with the noise-model weights of the
// paper's noise, in about 0.3 %. So num_swarms independent swarms all fail
// with about that probability to the power num_swarms. num_swarms = 1 with
// polish = false is the paper's algorithm.
//
// Stopping: each swarm after max_iterations (iter_max of (14)), or earlier
// when its best fitness has improved by less than stagnation_tolerance
// (relative) over the last stagnation_iterations iterations.
//
// Polish (not in the paper; on by default, `polish`): Levenberg-Marquardt
// on the same fitness (16) from each swarm's G, over the tangent space
// R_X Exp(w_X), t_X + v_X (likewise Z), translations kept in their boxes
// (steps are projected onto them, and only decreases are accepted); with a
// noise model the weights are re-derived at the polished |t_X| and the
// polish repeated until they hold still. The swarms then only have to find
// the basin of the minimum; the polish reaches it to rounding, which the
// swarm alone does not: on the paper's data with its noise, a swarm alone
// ends several times above the minimum fitness after thousands of
// iterations (the valley is narrow and diagonal: an error in R_Z moves the
// best t_Z by that angle times |t_B|, and PSO is not rotation-invariant).
// This is the paper's comparison partner (LM) used as a final step: say so
// when comparing "MPSO" with LM. The benchmark bench/mpso_benchmark.cc
// measures the swarm with and without it.
//
// Determinism and threads: particle j of swarm s draws from its own stream
// Rng(DeriveSeed(seed, s * swarm_size + j)) (random.h). The swarms are
// independent, so they run in parallel: each of num_threads threads (0: the
// hardware's, at most num_swarms) runs a fixed block of whole swarms, with
// no synchronization until they are all done, and the final choice is
// sequential. The same seed and options give the same result bit for bit
// whatever the number of threads. (Splitting one swarm over threads needs a
// barrier per iteration, ~20 particles or ~10 us of work; on the shared
// 2-core machine it was slower than one thread, so one swarm runs on one.)
//
// Speed: f is a quadratic form in y = [1, vec(R_X), vec(R_Z), t_X, t_Z]
// (the layout of equation (10), kronecker_system.h): f = |U y|^2 (+ the
// penalties), U the 25 x 25 upper-triangular square root of
// mu1 D_rot^T D_rot + mu2 D_trans^T D_trans, accumulated once in O(n) (its
// eigenvalues below 1e-13 of the largest, the rounding of M, set to zero).
// An evaluation costs ~350 multiply-adds whatever n, and |U y|^2 is smooth
// and accurate near a zero minimum, where y^T M y would lose it to
// cancellation between large terms.
//
// Paper: Zhang Xu, Li Aiguo, Ma Zi, Hu Ying, "Simultaneous calibration of the
// robot hand-eye relation and the robot base-to-world relation", section 3.2.
#ifndef AXZB_SOLVERS_MPSO_H_
#define AXZB_SOLVERS_MPSO_H_

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "axzb/core/problem.h"
#include "axzb/core/rigid3.h"
#include "axzb/core/status.h"
#include "axzb/solvers/result.h"

namespace axzb {

// A search box for a translation, per component, in the data's length unit.
struct MpsoBox {
  Eigen::Vector3d lo = Eigen::Vector3d::Zero();
  Eigen::Vector3d hi = Eigen::Vector3d::Zero();
  // The cube [lo, hi]^3.
  static MpsoBox Cube(double lo, double hi);
};

enum class MpsoMutationScale {
  kRange,     // variance 1/k in units of the coordinate's half range; default
  kAbsolute,  // variance 1/k in the parameter's own unit (the paper, literally)
};

struct MpsoOptions {
  // n_p, the number of particles of one swarm, and the number of
  // independent swarms (see above). The defaults, 8 x 20 particles and 100
  // iterations (16000 evaluations), put no run of the paper's experiment far
  // from the optimum (0 of 900 at n = 10-40, benchmark), about 0.5 % at the
  // minimum n = 3.
  int swarm_size = 20;
  int num_swarms = 8;
  // iter_max of (14), and the iteration limit.
  int max_iterations = 100;
  // Stop when every swarm's best fitness improved by less than
  // stagnation_tolerance times itself over the last stagnation_iterations
  // iterations; a tolerance of 0 stops only on no improvement at all.
  int stagnation_iterations = 50;
  double stagnation_tolerance = 1e-6;
  // Inertia of (14), acceleration factors of (12), sigma of v_max.
  double w_max = 0.9;
  double w_min = 0.4;
  double c1 = 2.0;
  double c2 = 2.0;
  double velocity_clamp = 0.5;
  // Mutation (15): probability per coordinate (default 1/d), scale.
  double mutation_probability = 1.0 / 14.0;
  MpsoMutationScale mutation_scale = MpsoMutationScale::kRange;
  // Normalize quaternions inside f (mu3, mu4 terms vanish); false: the
  // paper's unnormalized quaternions with the penalties, mu3 = mu4 =
  // penalty_weight * n * mu1.
  bool normalize_quaternions = true;
  double penalty_weight = 1.0;
  // Translation search boxes; default: derived from the data (see above).
  std::optional<MpsoBox> range_tX;
  std::optional<MpsoBox> range_tZ;
  // The final Levenberg-Marquardt polish (see above) and its iteration limit.
  bool polish = true;
  // Per round of weights (see above).
  int polish_max_iterations = 100;
  uint64_t seed = 1;
  // Threads running the swarms; 0: std::thread::hardware_concurrency().
  // Never changes the result.
  int num_threads = 0;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

// The result and the best fitness of all swarms after each iteration
// (history[k - 1] after iteration k, a swarm that stopped early counting
// with its last; before the polish).
struct MpsoSolution {
  CalibrationResult result;
  std::vector<double> history;
};

// info keys: "evaluations" (of f, swarms and polish),
// "swarm_fitness" (f at the G the answer comes from, before the polish),
// "final_fitness" (f at the result, with the polish's final weights when it
// ran), "polish_iterations" (all swarms, all rounds), "swarms_at_best" (with
// the polish: how many swarms ended in the answer's minimum; a warning says
// so when only one of three or more did), "stopped_on_stagnation" (1 when
// every swarm did), "iterations" (of the longest swarm),
// "weight_rotation" (mu1, of the swarm),
// "weight_translation" (mu2, per squared length unit), "range_tx",
// "range_tz" (the largest half range of each translation box).
MpsoSolution SolveMpsoWithHistory(const Problem& problem,
                                  const MpsoOptions& options = {});
CalibrationResult SolveMpso(const Problem& problem,
                            const MpsoOptions& options = {});

// The fitness (16) at (X, Z) as SolveMpso defines it for `problem` and
// `options` (normalized rotations, |t_X| of this X in the weights).
StatusOr<double> MpsoFitness(const Problem& problem, const Rigid3& X,
                             const Rigid3& Z, const MpsoOptions& options = {});

// The polish alone, from (X0, Z0) instead of the swarm's best: the local
// minimum of (16) near a given start (tests, benchmarks: the reference
// optimum that SolveMpso should reach). info: "final_fitness",
// "polish_iterations", "evaluations".
CalibrationResult PolishMpso(const Problem& problem, const Rigid3& X0,
                             const Rigid3& Z0, const MpsoOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_MPSO_H_
