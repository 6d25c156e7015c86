#include "axzb/solvers/mpso.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <thread>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <Eigen/SVD>

#include "axzb/core/random.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"
#include "axzb/numerics/vec.h"
#include "axzb/solvers/internal/cores.h"
#include "axzb/solvers/internal/input.h"
#include "axzb/solvers/internal/kronecker_system.h"
#include "axzb/solvers/internal/mpso_swarm.h"

namespace axzb {

MpsoBox MpsoBox::Cube(double lo, double hi) {
  return {Eigen::Vector3d::Constant(lo), Eigen::Vector3d::Constant(hi)};
}

namespace {

bool ValidBox(const std::optional<MpsoBox>& box, const char* name, std::string* error) {
  if (!box || (box->lo.allFinite() && box->hi.allFinite() &&
               (box->lo.array() < box->hi.array()).all())) {
    return true;
  }
  *error = std::string("mpso: ") + name +
           " is empty or not finite: every component needs lo < hi";
  return false;
}

}  // namespace

bool MpsoOptions::IsValid(std::string* error) const {
  const auto fail = [error](const char* message) {
    *error = std::string("mpso: ") + message;
    return false;
  };
  if (swarm_size < 2) return fail("swarm_size must be at least 2");
  if (num_swarms < 1) return fail("num_swarms must be at least 1");
  if (max_iterations < 1) return fail("max_iterations must be at least 1");
  if (stagnation_iterations < 1) return fail("stagnation_iterations must be at least 1");
  if (!(stagnation_tolerance >= 0.0 && std::isfinite(stagnation_tolerance))) {
    return fail("stagnation_tolerance must be finite and >= 0");
  }
  if (!(w_min >= 0.0 && w_min <= w_max && w_max <= 1.0)) {
    return fail("inertia needs 0 <= w_min <= w_max <= 1");
  }
  if (!(c1 >= 0.0 && c2 >= 0.0 && std::isfinite(c1) && std::isfinite(c2))) {
    return fail("c1 and c2 must be finite and >= 0");
  }
  if (!(velocity_clamp > 0.0 && velocity_clamp <= 1.0)) {
    return fail("velocity_clamp (sigma of v_max) must be in (0, 1]");
  }
  if (!(mutation_probability >= 0.0 && mutation_probability <= 1.0)) {
    return fail("mutation_probability must be in [0, 1]");
  }
  if (!(penalty_weight > 0.0 && std::isfinite(penalty_weight))) {
    return fail("penalty_weight must be finite and > 0");
  }
  if (polish_max_iterations < 0) return fail("polish_max_iterations must be >= 0");
  if (num_threads < 0) return fail("num_threads must be >= 0 (0: all cores)");
  if (!(observability_tolerance_rad >= 0.0)) {
    return fail("observability_tolerance_rad must be >= 0");
  }
  return ValidBox(range_tX, "range_tX", error) && ValidBox(range_tZ, "range_tZ", error);
}

std::vector<SummaryField> MpsoSummary::Fields() const {
  std::vector<SummaryField> fields = {
      {"iterations", static_cast<double>(iterations)},
      {"evaluations", evaluations},
      {"swarm_fitness", swarm_fitness},
      {"final_fitness", final_fitness},
      {"polish_iterations", static_cast<double>(polish_iterations)},
      {"stopped_on_stagnation", stopped_on_stagnation ? 1.0 : 0.0},
      {"weight_rotation", weight_rotation},
      {"weight_translation", weight_translation},
      {"final_weight_rotation", final_weight_rotation},
      {"final_weight_translation", final_weight_translation},
      {"noise_estimated", noise_estimated ? 1.0 : 0.0},
      {"reweight_rounds", static_cast<double>(reweight_rounds)},
      {"range_tx", range_tx},
      {"range_tz", range_tz}};
  if (polished) fields.push_back({"swarms_at_best", static_cast<double>(swarms_at_best)});
  return fields;
}

namespace internal {

// Equations (12), (13), then the mutation (15), then the walls.
void MoveParticle(const MpsoOptions& o, const MpsoCoords& mutation_sd, const MpsoCoords& g,
                  double inertia, int k, MpsoParticle* p) {
  const double vmax = o.velocity_clamp;
  for (int d = 0; d < kMpsoDim; ++d) {
    const double r1 = p->rng.Uniform(), r2 = p->rng.Uniform();
    const double v = inertia * p->v[d] + o.c1 * r1 * (p->best_u[d] - p->u[d]) +
                     o.c2 * r2 * (g[d] - p->u[d]);
    p->v[d] = std::clamp(v, -vmax, vmax);
    p->u[d] += p->v[d];
  }
  const double sd = 1.0 / std::sqrt(static_cast<double>(k));
  for (int d = 0; d < kMpsoDim; ++d) {
    if (p->rng.Uniform() < o.mutation_probability) p->u[d] += mutation_sd[d] * sd * p->rng.Gaussian();
  }
  for (int d = 0; d < kMpsoDim; ++d) {
    if (p->u[d] > 1.0 || p->u[d] < -1.0) {
      p->u[d] = std::clamp(p->u[d], -1.0, 1.0);
      p->v[d] = 0.0;
    }
  }
}

}  // namespace internal

namespace {

using internal::kMpsoDim;
constexpr int kDim = kMpsoDim;
constexpr int kQx = 0, kQz = 4, kTx = 8, kTz = 11;  // offsets in x
constexpr int kPacked = kKronCols * (kKronCols + 1) / 2;
constexpr int kRefineRounds = 4;
constexpr int kReweightRounds = 6;
constexpr double kEigenvalueFloor = 1e-13;

using Coords = internal::MpsoCoords;
using Vector25 = Eigen::Matrix<double, kKronCols, 1>;
using Matrix25 = Eigen::Matrix<double, kKronCols, kKronCols>;
using Vector12 = Eigen::Matrix<double, 12, 1>;
using Matrix12 = Eigen::Matrix<double, 12, 12>;

double Square(double v) { return v * v; }

// The homogeneous rotation form of q = (w, x, y, z) times `scale`, row-major
// into r[0..8]: |q|^2 R(q / |q|) for scale 1, the rotation for 1 / |q|^2.
void QuaternionToMatrix(const double* q, double scale, double* r) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double ww = w * w, xx = x * x, yy = y * y, zz = z * z;
  const double s2 = 2.0 * scale;
  r[0] = scale * (ww + xx - yy - zz);
  r[1] = s2 * (x * y - w * z);
  r[2] = s2 * (x * z + w * y);
  r[3] = s2 * (x * y + w * z);
  r[4] = scale * (ww - xx + yy - zz);
  r[5] = s2 * (y * z - w * x);
  r[6] = s2 * (x * z - w * y);
  r[7] = s2 * (y * z + w * x);
  r[8] = scale * (ww - xx - yy + zz);
}

Vector25 Stack(const Rigid3& X, const Rigid3& Z) { return StackUnknowns(X, Z); }

// Everything the search needs from the data, with translations in units of
// the characteristic length L0 (so that sums and coordinates are O(1)).
struct Setup {
  double L0 = 1.0;
  int n = 0;
  std::optional<NoiseModel> noise;  // GivenNoise: nullopt means estimate it
  Matrix25 rot_rows = Matrix25::Zero();    // D_rot^T D_rot
  Matrix25 trans_rows = Matrix25::Zero();  // D_trans^T D_trans
  // x = center + half * u, per coordinate of x (quaternions: 0 +- 1).
  Coords center{};
  Coords half{};
};

double Spread(const std::vector<Eigen::Vector3d>& t) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3d& v : t) mean += v;
  mean /= static_cast<double>(t.size());
  double sum = 0.0;
  for (const Eigen::Vector3d& v : t) sum += (v - mean).squaredNorm();
  return sum;
}

StatusOr<Setup> PrepareSwarm(const Problem& problem, const MpsoOptions& options) {
  Setup s;
  const std::vector<PosePair>& pairs = problem.pairs;
  s.n = static_cast<int>(pairs.size());
  s.L0 = CharacteristicLength(pairs);
  s.noise = GivenNoise(problem);
  KroneckerNormalEquations normal;
  Eigen::Matrix3d sum_ra = Eigen::Matrix3d::Zero(), sum_rb = Eigen::Matrix3d::Zero();
  std::vector<Eigen::Vector3d> ta, tb, ua, ub;
  for (const PosePair& pair : pairs) {
    PosePair scaled = pair;
    scaled.A.translation /= s.L0;
    scaled.B.translation /= s.L0;
    normal.Add(scaled);
    sum_ra += pair.A.rotation;
    sum_rb += pair.B.rotation;
    ta.push_back(scaled.A.translation);
    tb.push_back(scaled.B.translation);
    ua.push_back(pair.A.rotation.transpose() * scaled.A.translation);
    ub.push_back(pair.B.rotation.transpose() * scaled.B.translation);
  }
  s.rot_rows = normal.RotationRows();
  s.trans_rows = normal.TranslationRows();

  // The translation bounds of the header: |t|^2 <= 2 n (V_A + V_B) / (n^2 - s1^2).
  const double n = s.n;
  const double s1 = std::max(Eigen::JacobiSVD<Eigen::Matrix3d>(sum_ra).singularValues()(0),
                             Eigen::JacobiSVD<Eigen::Matrix3d>(sum_rb).singularValues()(0));
  const double denominator = (n - s1) * (n + s1);
  const double bound_x = std::sqrt(2.0 * n * (Spread(ta) + Spread(tb)) / denominator);
  const double bound_z = std::sqrt(2.0 * n * (Spread(ua) + Spread(ub)) / denominator);
  if ((!options.range_tX && !(std::isfinite(bound_x) && bound_x > 0.0)) ||
      (!options.range_tZ && !(std::isfinite(bound_z) && bound_z > 0.0))) {
    return Check::Fail(Status::kDegenerate,
                            "degenerate motion: the rotations do not bound the translations; "
                            "give range_tX and range_tZ");
  }
  for (int i = 0; i < 8; ++i) s.half[i] = 1.0;
  const auto set_box = [&](const std::optional<MpsoBox>& box, double bound, int at) {
    for (int i = 0; i < 3; ++i) {
      if (box) {
        s.center[at + i] = 0.5 * (box->lo(i) + box->hi(i)) / s.L0;
        s.half[at + i] = 0.5 * (box->hi(i) - box->lo(i)) / s.L0;
      } else {
        s.half[at + i] = bound;
      }
    }
  };
  set_box(options.range_tX, bound_x, kTx);
  set_box(options.range_tZ, bound_z, kTz);
  return s;
}

// mu1 and mu2 of (16), mu2 per squared data unit (header: weights).
struct Weights {
  double rotation = 1.0;
  double translation = 1.0;
};

// mu1 = 1 / s_r^2, mu2 = 1 / s_t^2 from the expected squared row residuals
// (model/noise.h, data units), the balance s_t / s_r clamped as
// BalanceLength does; the data's scale (mu1 = 1, mu2 = 1 / L0^2) when the
// rows are exact.
Weights WeightsOf(const RowNoise& row, double L0) {
  const std::optional<double> balance = BalanceLength(row, L0);
  if (!balance) return {1.0, 1.0 / Square(L0)};
  const double s = std::max(std::sqrt(row.rotation), std::sqrt(row.translation) / *balance);
  return {1.0 / Square(s), 1.0 / Square(s * *balance)};
}

// The weights of a given noise model at |t_X| (data units); the data's scale
// without one (the swarm's weights, before any fit).
Weights ModelWeights(const Setup& s, double tx_norm) {
  if (!s.noise) return {1.0, 1.0 / Square(s.L0)};
  return WeightsOf(RowNoiseOf(*s.noise, tx_norm), s.L0);
}

// Without a model, the weights estimated from the rows' residuals at (X, Z)
// (internal units; RowNoiseAt); with one, ModelWeights at this |t_X|.
Weights WeightsAt(const Setup& s, const Rigid3& X, const Rigid3& Z) {
  if (s.noise) return ModelWeights(s, s.L0 * X.translation.norm());
  RowNoise row = RowNoiseAt(s.rot_rows, s.trans_rows, s.n, X, Z);
  row.translation *= Square(s.L0);
  return WeightsOf(row, s.L0);
}

// U with U^T U = M = mu1 D_rot^T D_rot + mu2 D_trans^T D_trans (internal
// units), upper triangular: from the eigen-decomposition M = V L V^T, the R
// factor of L^(1/2) V^T.
Matrix25 SquareRoot(const Setup& s, const Weights& w) {
  const Matrix25 M = w.rotation * s.rot_rows + (w.translation * Square(s.L0)) * s.trans_rows;
  const Eigen::SelfAdjointEigenSolver<Matrix25> eig(M);
  // Eigenvalues below the rounding of M are zero: otherwise an exact
  // minimum would keep f ~ 1e-16 |M| instead of ~0.
  const double floor = kEigenvalueFloor * eig.eigenvalues().maxCoeff();
  const Vector25 root =
      eig.eigenvalues().unaryExpr([floor](double l) { return l > floor ? std::sqrt(l) : 0.0; });
  const Matrix25 W = root.asDiagonal() * eig.eigenvectors().transpose();
  return Eigen::HouseholderQR<Matrix25>(W).matrixQR().triangularView<Eigen::Upper>();
}

// f of (16) at the coordinates x (internal units).
class Fitness {
 public:
  Fitness(const Matrix25& U, bool normalize, double penalty)
      : normalize_(normalize), penalty_(penalty) {
    int k = 0;
    for (int i = 0; i < kKronCols; ++i) {
      for (int j = i; j < kKronCols; ++j) packed_[k++] = U(i, j);
    }
  }

  double operator()(const Coords& x) const {
    double y[kKronCols];
    y[kKronColB] = 1.0;
    double penalty = 0.0;
    for (int side = 0; side < 2; ++side) {
      const double* q = &x[side == 0 ? kQx : kQz];
      const double q2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
      double scale = 1.0;
      if (normalize_) {
        if (!(q2 > 1e-24)) return std::numeric_limits<double>::infinity();
        scale = 1.0 / q2;
      } else {
        penalty += 3.0 * Square(q2 * q2 - 1.0);  // ||R R^T - I||_F^2
      }
      QuaternionToMatrix(q, scale, y + (side == 0 ? kKronColRx : kKronColRz));
    }
    for (int i = 0; i < 3; ++i) {
      y[kKronColTx + i] = x[kTx + i];
      y[kKronColTz + i] = x[kTz + i];
    }
    double f = 0.0;
    const double* u = packed_.data();
    for (int i = 0; i < kKronCols; ++i) {
      double row = 0.0;
      for (int j = i; j < kKronCols; ++j) row += *u++ * y[j];
      f += row * row;
    }
    return f + penalty_ * penalty;
  }

 private:
  std::array<double, kPacked> packed_;
  bool normalize_;
  double penalty_;  // mu3 = mu4
};

// The pose of x: rotation of the normalized quaternion (the identity for
// q = 0, which only the penalty variant can reach), translation.
Rigid3 PoseOf(const Coords& x, int q_at, int t_at) {
  const double* q = &x[q_at];
  const double q2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  Rigid3 pose;
  if (q2 > 1e-24) {
    double r[9];
    QuaternionToMatrix(q, 1.0 / q2, r);
    for (int i = 0; i < 9; ++i) pose.rotation(i / 3, i % 3) = r[i];
  }
  pose.translation = Eigen::Vector3d(x[t_at], x[t_at + 1], x[t_at + 2]);
  return pose;
}

void ClampInto(const Setup& s, int t_at, Eigen::Vector3d* t) {
  for (int i = 0; i < 3; ++i) {
    const double c = s.center[t_at + i], h = s.half[t_at + i];
    (*t)(i) = std::clamp((*t)(i), c - h, c + h);
  }
}

struct Polished {
  Rigid3 X, Z;  // internal units
  double fitness = 0.0;
  int iterations = 0;
  int evaluations = 0;
};

// Levenberg-Marquardt on |U y(X, Z)|^2 over R_X Exp(w_X), t_X + v_X,
// R_Z Exp(w_Z), t_Z + v_Z, translations projected onto their boxes.
Polished Polish(const Matrix25& U, const Setup& s, Rigid3 X, Rigid3 Z, int max_iterations) {
  ClampInto(s, kTx, &X.translation);
  ClampInto(s, kTz, &Z.translation);
  Polished p;
  Vector25 r = U * Stack(X, Z);
  p.fitness = r.squaredNorm();
  p.evaluations = 1;
  double lambda = 1e-6;
  for (; p.iterations < max_iterations; ++p.iterations) {
    Eigen::Matrix<double, kKronCols, 12> dy = Eigen::Matrix<double, kKronCols, 12>::Zero();
    for (int k = 0; k < 3; ++k) {
      const Eigen::Matrix3d dRx = X.rotation * Hat(Eigen::Vector3d::Unit(k));
      const Eigen::Matrix3d dRz = Z.rotation * Hat(Eigen::Vector3d::Unit(k));
      for (int i = 0; i < 9; ++i) {
        dy(kKronColRx + i, k) = dRx(i / 3, i % 3);
        dy(kKronColRz + i, 6 + k) = dRz(i / 3, i % 3);
      }
      dy(kKronColTx + k, 3 + k) = 1.0;
      dy(kKronColTz + k, 9 + k) = 1.0;
    }
    const Eigen::Matrix<double, kKronCols, 12> J = U * dy;
    const Matrix12 H = J.transpose() * J;
    const Vector12 g = J.transpose() * r;
    const Vector12 damping = H.diagonal().cwiseMax(1e-12 * H.diagonal().maxCoeff());
    bool accepted = false;
    Vector12 step = Vector12::Zero();
    for (; lambda < 1e12; lambda *= 10.0) {
      Matrix12 damped = H;
      damped.diagonal() += lambda * damping;
      step = damped.ldlt().solve(-g);
      Rigid3 X_new(X.rotation * ExpSO3(step.segment<3>(0)), X.translation + step.segment<3>(3));
      Rigid3 Z_new(Z.rotation * ExpSO3(step.segment<3>(6)), Z.translation + step.segment<3>(9));
      ClampInto(s, kTx, &X_new.translation);
      ClampInto(s, kTz, &Z_new.translation);
      const Vector25 r_new = U * Stack(X_new, Z_new);
      const double f_new = r_new.squaredNorm();
      ++p.evaluations;
      if (f_new < p.fitness) {
        X = X_new;
        Z = Z_new;
        r = r_new;
        p.fitness = f_new;
        lambda = std::max(lambda * 0.1, 1e-12);
        accepted = true;
        break;
      }
    }
    if (!accepted || step.norm() < 1e-13) break;
  }
  p.X = X;
  p.Z = Z;
  return p;
}

// Polish with weights from `choose` at the current estimate, re-derived
// after each round until they hold still (relative 1e-9) or `rounds` ran.
template <typename Choose>
Polished Refine(const Setup& s, Choose choose, const Rigid3& X, const Rigid3& Z,
                int max_iterations, int rounds, Weights* final_weights, int* rounds_run) {
  Polished p;
  p.X = X;
  p.Z = Z;
  Weights weights = choose(X, Z);
  int iterations = 0, evaluations = 0, round = 0;
  while (round < rounds) {
    ++round;
    p = Polish(SquareRoot(s, weights), s, p.X, p.Z, max_iterations);
    iterations += p.iterations;
    evaluations += p.evaluations;
    const Weights next = choose(p.X, p.Z);
    if (std::abs(next.translation / weights.translation - 1.0) < 1e-9 &&
        std::abs(next.rotation / weights.rotation - 1.0) < 1e-9) {
      break;
    }
    weights = next;
  }
  // The fitness under the weights of the last polish.
  if (final_weights) *final_weights = weights;
  if (rounds_run) *rounds_run = round;
  p.iterations = iterations;
  p.evaluations = evaluations;
  return p;
}

// The polish of a swarm's G (or a given start): with a model, its weights at
// the current |t_X|; without one, the data's scale, comparable across
// swarms.
Polished RefineWithModel(const Setup& s, const Rigid3& X, const Rigid3& Z, int max_iterations,
                         Weights* final_weights = nullptr) {
  const auto choose = [&s](const Rigid3& X_, const Rigid3&) { return ModelWeights(s, s.L0 * X_.translation.norm()); };
  return Refine(s, choose, X, Z, max_iterations, kRefineRounds, final_weights, nullptr);
}

// Without a model: solve, estimate the weights from the residuals, polish,
// until the weights hold still (model/noise.h: every weighted method uses
// the residuals' estimate).
Polished RefineEstimated(const Setup& s, const Rigid3& X, const Rigid3& Z, int max_iterations,
                         Weights* final_weights, int* rounds_run) {
  const auto choose = [&s](const Rigid3& X_, const Rigid3& Z_) { return WeightsAt(s, X_, Z_); };
  return Refine(s, choose, X, Z, max_iterations, kReweightRounds, final_weights, rounds_run);
}

Rigid3 ToDataUnits(Rigid3 pose, double L0) {
  pose.translation *= L0;
  return pose;
}

// One swarm of the search: its best fitness after each iteration, its G
// and the end of the polish (or G itself, with its fitness, without).
struct SwarmRun {
  std::vector<double> history;
  bool stagnated = false;
  double evaluations = 0.0;
  int polish_iterations = 0;
  Polished end;
};

// Equations (12)-(15) for swarm `index` until max_iterations or stagnation,
// then the polish of its G.
SwarmRun RunSwarm(const Setup& s, const Fitness& fitness, const Matrix25& root,
                  const MpsoOptions& o, int index) {
  Coords mutation_sd;
  for (int d = 0; d < kDim; ++d) {
    mutation_sd[d] = o.mutation_scale == MpsoMutationScale::kRange
                         ? 1.0
                         : 1.0 / (d < kTx ? s.half[d] : s.half[d] * s.L0);
  }
  const auto to_x = [&s](const Coords& u) {
    Coords x;
    for (int d = 0; d < kDim; ++d) x[d] = s.center[d] + s.half[d] * u[d];
    return x;
  };
  // Positions uniform in the ranges, velocities in +-v_max.
  std::vector<internal::MpsoParticle> swarm;
  swarm.reserve(o.swarm_size);
  for (int j = 0; j < o.swarm_size; ++j) {
    const uint64_t stream = static_cast<uint64_t>(index) * o.swarm_size + j;
    internal::MpsoParticle& p = swarm.emplace_back(DeriveSeed(o.seed, stream));
    for (int d = 0; d < kDim; ++d) p.u[d] = p.rng.Uniform(-1.0, 1.0);
    for (int d = 0; d < kDim; ++d) p.v[d] = p.rng.Uniform(-o.velocity_clamp, o.velocity_clamp);
  }
  SwarmRun run;
  Coords g{};
  for (int k = 0; k < o.max_iterations && !run.stagnated; ++k) {
    if (k > 0) {
      const double inertia = o.w_max - (o.w_max - o.w_min) * k / o.max_iterations;  // (14)
      for (internal::MpsoParticle& p : swarm) internal::MoveParticle(o, mutation_sd, g, inertia, k, &p);
    }
    int best = 0;
    for (int j = 0; j < o.swarm_size; ++j) {
      internal::MpsoParticle& p = swarm[j];
      const double f = fitness(to_x(p.u));
      if (f < p.best_f) {
        p.best_f = f;
        p.best_u = p.u;
      }
      if (p.best_f < swarm[best].best_f) best = j;
    }
    g = swarm[best].best_u;
    run.history.push_back(swarm[best].best_f);
    const int window = o.stagnation_iterations;
    if (k >= window) {
      const double before = run.history[k - window], now = run.history[k];
      run.stagnated = std::isfinite(before) && before - now <= o.stagnation_tolerance * before;
    }
  }
  run.evaluations = static_cast<double>(run.history.size()) * o.swarm_size;

  const Coords x = to_x(g);
  run.end.X = PoseOf(x, kQx, kTx);
  run.end.Z = PoseOf(x, kQz, kTz);
  if (o.polish) {
    run.end = RefineWithModel(s, run.end.X, run.end.Z, o.polish_max_iterations);
    run.polish_iterations = run.end.iterations;
    run.evaluations += run.end.evaluations;
  } else {
    run.end.fitness = (root * Stack(run.end.X, run.end.Z)).squaredNorm();
  }
  return run;
}

}  // namespace

Solution<MpsoSummary> SolveMpso(const Problem& problem, const MpsoOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kMpso, problem, options,
                                                 options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return internal::MpsoCore(problem, options);
}

Solution<MpsoSummary> internal::MpsoCore(const Problem& problem, const MpsoOptions& options) {
  const StatusOr<Setup> prepared = PrepareSwarm(problem, options);
  if (!prepared.ok()) return prepared.check;
  const Setup& s = prepared.value;
  const Eigen::Vector3d tx_center(s.center[kTx], s.center[kTx + 1], s.center[kTx + 2]);
  const Weights weights = ModelWeights(s, s.L0 * tx_center.norm());
  const Matrix25 root = SquareRoot(s, weights);
  const Fitness fitness(root, options.normalize_quaternions,
                        options.penalty_weight * s.n * weights.rotation);

  // Swarms are independent: each thread runs a fixed block of them.
  const int ns = options.num_swarms;
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(options.num_threads > 0 ? options.num_threads : hardware, ns);
  std::vector<SwarmRun> runs(ns);
  const auto run_block = [&](int t) {
    for (int i = t * ns / threads; i < (t + 1) * ns / threads; ++i) {
      runs[i] = RunSwarm(s, fitness, root, options, i);
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(run_block, t);
  run_block(0);
  for (std::thread& w : workers) w.join();

  // The answer: the lowest final fitness (ties: the lower swarm).
  int winner = 0;
  size_t iterations = 0;
  double evaluations = 0.0;
  int polish_iterations = 0;
  bool all_stagnated = true;
  for (int i = 0; i < ns; ++i) {
    if (runs[i].end.fitness < runs[winner].end.fitness) winner = i;
    iterations = std::max(iterations, runs[i].history.size());
    evaluations += runs[i].evaluations;
    polish_iterations += runs[i].polish_iterations;
    all_stagnated = all_stagnated && runs[i].stagnated;
  }
  Solution<MpsoSummary> result;
  MpsoSummary& summary = result.summary;
  // A swarm that stopped early keeps its last best.
  for (size_t k = 0; k < iterations; ++k) {
    double best = std::numeric_limits<double>::infinity();
    for (const SwarmRun& r : runs) best = std::min(best, r.history[std::min(k, r.history.size() - 1)]);
    summary.history.push_back(best);
  }
  const SwarmRun& won = runs[winner];
  Polished end = won.end;
  Weights final_weights = options.polish ? ModelWeights(s, s.L0 * end.X.translation.norm()) : weights;
  summary.noise_estimated = !s.noise.has_value() && options.estimate_weights;
  if (options.polish && !s.noise && options.estimate_weights) {
    end = RefineEstimated(s, end.X, end.Z, options.polish_max_iterations, &final_weights,
                          &summary.reweight_rounds);
    polish_iterations += end.iterations;
    evaluations += end.evaluations;
  }
  result.status = Status::kOk;
  result.X = ToDataUnits(end.X, s.L0);
  result.Z = ToDataUnits(end.Z, s.L0);
  summary.polished = options.polish;
  if (options.polish) {
    // Swarms whose polished G is the same minimum (to 1e-6, or 1e-9 n absolute).
    int agreeing = 0;
    for (const SwarmRun& r : runs) {
      agreeing += r.end.fitness <= won.end.fitness * (1.0 + 1e-6) + 1e-9 * s.n;
    }
    summary.swarms_at_best = agreeing;
    if (agreeing == 1 && ns >= 3) {
      result.warnings.push_back(
          "mpso: only one of " + std::to_string(ns) +
          " swarms reached the best minimum; the search is marginal on these data "
          "(more swarms or particles make it surer)");
    }
  }
  summary.iterations = static_cast<int>(iterations);
  summary.evaluations = evaluations;
  summary.swarm_fitness = won.history.back();
  summary.final_fitness = end.fitness;
  summary.polish_iterations = polish_iterations;
  summary.stopped_on_stagnation = all_stagnated;
  summary.weight_rotation = weights.rotation;
  summary.weight_translation = weights.translation;
  summary.final_weight_rotation = final_weights.rotation;
  summary.final_weight_translation = final_weights.translation;
  summary.range_tx = s.L0 * *std::max_element(s.half.begin() + kTx, s.half.begin() + kTz);
  summary.range_tz = s.L0 * *std::max_element(s.half.begin() + kTz, s.half.end());
  return result;
}

namespace {

// The public entry points' validation (as SolveMpso's), then the swarm's setup.
StatusOr<Setup> CheckedSwarm(const Problem& problem, const MpsoOptions& options) {
  const Check check = internal::CheckSolverInput(Method::kMpso, problem, options,
                                                 options.observability_tolerance_rad);
  if (!check.ok()) return check;
  return PrepareSwarm(problem, options);
}

}  // namespace

StatusOr<double> MpsoFitness(const Problem& problem, const Rigid3& X, const Rigid3& Z,
                             const MpsoOptions& options) {
  const StatusOr<Setup> prepared = CheckedSwarm(problem, options);
  if (!prepared.ok()) return prepared.check;
  const Setup& s = prepared.value;
  const Rigid3 X_internal(X.rotation, X.translation / s.L0);
  const Rigid3 Z_internal(Z.rotation, Z.translation / s.L0);
  const Weights w = ModelWeights(s, X.translation.norm());
  return (SquareRoot(s, w) * Stack(X_internal, Z_internal)).squaredNorm();
}

Solution<MpsoSummary> PolishMpso(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                 const MpsoOptions& options) {
  const StatusOr<Setup> prepared = CheckedSwarm(problem, options);
  if (!prepared.ok()) return prepared.check;
  const Setup& s = prepared.value;
  Solution<MpsoSummary> result;
  MpsoSummary& summary = result.summary;
  Weights weights;
  Polished p = RefineWithModel(s, Rigid3(X0.rotation, X0.translation / s.L0),
                               Rigid3(Z0.rotation, Z0.translation / s.L0),
                               options.polish_max_iterations, &weights);
  summary.noise_estimated = !s.noise.has_value() && options.estimate_weights;
  if (summary.noise_estimated) {
    const Polished first = p;
    p = RefineEstimated(s, first.X, first.Z, options.polish_max_iterations, &weights,
                        &summary.reweight_rounds);
    p.iterations += first.iterations;
    p.evaluations += first.evaluations;
  }
  result.status = Status::kOk;
  result.X = ToDataUnits(p.X, s.L0);
  result.Z = ToDataUnits(p.Z, s.L0);
  summary.final_fitness = p.fitness;
  summary.polish_iterations = p.iterations;
  summary.evaluations = p.evaluations;
  summary.final_weight_rotation = weights.rotation;
  summary.final_weight_translation = weights.translation;
  return result;
}

}  // namespace axzb
