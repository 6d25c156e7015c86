// `mpso`: the paper's algorithm 2, particle swarm optimization with mutation
// (docs/paper.md section 3), for A_i X = Z B_i (problem.h). Needs n >= 3 pairs
// whose relative rotations are about at least two axes, and a search range
// per parameter; no initial guess, none taken from any other method.
//
// Parameters (d = 14, as in the paper): x = [q_X, q_Z, t_X, t_Z], quaternions
// (w, x, y, z) of R_X, R_Z with every component in [-1, 1], translations in
// boxes (below), in the data's length unit.
//
// Fitness, minimized: equation (16) with its typo fixed (the paper prints
// R_Bi R_Z; equation (3) gives R_Z R_Bi):
//   f = mu1 sum_i ||R_Ai R_X - R_Z R_Bi||_F^2
//     + mu2 sum_i ||R_Ai t_X + t_Ai - R_Z t_Bi - t_Z||^2
//     + mu3 ||R_X R_X^T - I||_F^2 + mu4 ||R_Z R_Z^T - I||_F^2          (16)
//  - Quaternions are normalized inside f (the penalties vanish; default).
//    With normalize_quaternions = false, R(q) is the homogeneous quadratic
//    form of q (= |q|^2 R(q / |q|)) and the penalties mu3 = mu4 =
//    penalty_weight * n * mu1 pull |q| to 1: the paper's variant.
//  - Weights mu1 = 1 / s_r^2, mu2 = 1 / s_t^2, the expected squared residual
//    of an entry of a rotation row and of a translation row (model/noise.h:
//    RowNoiseOf, BalanceLength), so that f is dimensionless (about 12 n at
//    the optimum). With a noise model, s_r and s_t come from it at the
//    current |t_X|. Without one (GivenNoise), the swarms search with the
//    data's scale, mu1 = 1, mu2 = 1 / L0^2 (L0 = CharacteristicLength,
//    problem.h), and the best one's polish then re-estimates s_r, s_t from
//    the rows' residuals and polishes again until they hold still: solve,
//    estimate, re-weight, polish.
//
// Ranges: quaternion components in [-1, 1]; translations in the boxes
// range_tX, range_tZ when given, else the cubes [-T_X, T_X]^3, [-T_Z, T_Z]^3
// of a bound the data alone give: the relative motions satisfy
// A_j^-1 A_i X = X B_j^-1 B_i, whose translation part summed over all
// ordered pairs (i, j) bounds
//      |t_X|^2 <= 2 n (V_A + V_B) / (n^2 - s1^2),
// V = sum_i |t_i - mean(t)|^2 over the translations of A (of B), s1 the
// largest singular value of sum_i R_Ai (or of sum_i R_Bi if larger);
// likewise A_j A_i^-1 Z = Z B_j B_i^-1 bounds |t_Z| with R^T t in place of t.
// Rigorous on exact data, proportional to the length unit.
//
// Swarm, equations (12)-(14), on coordinates normalized to their ranges
// (x = c + h u, u in [-1, 1]^14):
//   v_j(k+1) = w v_j(k) + c1 r1 (p_j - u_j(k)) + c2 r2 (G - u_j(k))   (12)
//   u_j(k+1) = u_j(k) + v_j(k+1)                                      (13)
//   w = w_max - (w_max - w_min) k / iter_max                          (14)
// r1, r2 uniform on [0, 1) per coordinate, each velocity clamped to
// +-velocity_clamp (sigma of the paper, in half ranges); a coordinate
// leaving [-1, 1] stops at the wall with its velocity zeroed. (13) is as
// docs/paper.md reads it; the paper prints v_j(k). Mutation (15) as docs/paper.md reads
// it: after each move each coordinate, with probability
// mutation_probability, gets a Gaussian of variance 1/k (k the iteration),
// in units of its half range (kRange; the paper's literal reading, 1/k in
// the parameter's own unit, is kAbsolute and depends on the length unit).
// Synchronous updates: every particle is evaluated, then every p_j and G are
// updated (ties to the lower index), then every particle moves.
//
// Swarms: num_swarms independent swarms of swarm_size particles (restarts,
// not in the paper); the answer is the best of their polished G. Each
// stops after max_iterations, or when its best fitness improved by less
// than stagnation_tolerance (relative) over stagnation_iterations.
// num_swarms = 1 with polish = false is the paper's algorithm.
//
// Polish (not in the paper; on by default): Levenberg-Marquardt on (16)
// from each swarm's G over R_X Exp(w_X), t_X + v_X (likewise Z),
// translations kept in their boxes. The swarm finds the basin, the polish
// the minimum: this is the paper's comparison partner (LM) used as a final
// step; say so when comparing "MPSO" with LM (docs/results.md,
// bench/mpso_benchmark.cc).
//
// Determinism: particle j of swarm s draws from its own stream
// Rng(DeriveSeed(seed, s * swarm_size + j)) (random.h); whole swarms run in
// parallel on num_threads threads (0: the hardware's), and the choice among
// them is sequential, so the same seed and options give the same result bit
// for bit whatever the thread count.
//
// Speed: f is a quadratic form in y = [1, vec(R_X), vec(R_Z), t_X, t_Z] (the
// layout of equation (10), kronecker_system.h): f = |U y|^2 (+ penalties),
// U the 25 x 25 triangular square root of mu1 D_rot^T D_rot +
// mu2 D_trans^T D_trans, accumulated once in O(n); an evaluation costs a
// fixed ~350 multiply-adds whatever n.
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
#include "axzb/solvers/solution.h"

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
  // independent swarms (header; docs/results.md for how often the defaults end far
  // from the optimum).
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
  // Without a noise model, re-estimate the weights from the residuals after
  // the polish (above); false keeps the data's scale throughout (the
  // behaviour before the estimate, for comparison).
  bool estimate_weights = true;
  uint64_t seed = 1;
  // Threads running the swarms; 0: std::thread::hardware_concurrency().
  // Never changes the result.
  int num_threads = 0;
  // Passed to CheckObservable (validate.h).
  double observability_tolerance_rad = 1e-7;

  bool IsValid(std::string* error) const;
};

struct MpsoSummary {
  // The best fitness of all swarms after each iteration (history[k - 1]
  // after iteration k, a swarm that stopped early counting with its last),
  // before the polish. Not written out with Fields().
  std::vector<double> history;
  int iterations = 0;        // of the longest swarm
  double evaluations = 0.0;  // of f, swarms and polish
  double swarm_fitness = 0.0;  // f at the G the answer comes from, before the polish
  double final_fitness = 0.0;  // f at the result, under the final weights
  int polish_iterations = 0;   // all swarms, all rounds
  bool stopped_on_stagnation = false;  // every swarm did
  // mu1 and mu2 (per squared length unit) of the swarm, and at the result.
  double weight_rotation = 0.0;
  double weight_translation = 0.0;
  double final_weight_rotation = 0.0;
  double final_weight_translation = 0.0;
  bool noise_estimated = false;  // no noise model: weights from the residuals
  int reweight_rounds = 0;       // estimate-and-polish rounds then
  // The largest half range of each translation box.
  double range_tx = 0.0;
  double range_tz = 0.0;
  // With the polish: how many swarms ended in the answer's minimum (a
  // warning says so when only one of three or more did).
  bool polished = false;
  int swarms_at_best = 0;
  std::vector<SummaryField> Fields() const;
};

Solution<MpsoSummary> SolveMpso(const Problem& problem, const MpsoOptions& options = {});

// The fitness (16) at (X, Z) as the swarms of SolveMpso define it for
// `problem` and `options` (normalized rotations; with a noise model, its
// weights at this |t_X|; without one, the data's scale, which the final
// re-weighting then leaves: a fixed yardstick to compare estimates by).
StatusOr<double> MpsoFitness(const Problem& problem, const Rigid3& X,
                             const Rigid3& Z, const MpsoOptions& options = {});

// The polish alone, from (X0, Z0) instead of the swarm's best (with the
// same re-weighting without a noise model): the local minimum of (16) near
// a given start (tests, benchmarks: the reference optimum that SolveMpso
// should reach). Summary: final_fitness, polish_iterations, evaluations and
// the final weights.
Solution<MpsoSummary> PolishMpso(const Problem& problem, const Rigid3& X0,
                                 const Rigid3& Z0, const MpsoOptions& options = {});

}  // namespace axzb

#endif  // AXZB_SOLVERS_MPSO_H_
