#include "axzb/planning/plan.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/core/random.h"
#include "axzb/model/noise.h"
#include "axzb/numerics/information.h"
#include "axzb/numerics/statistics.h"

namespace axzb {

namespace {

using Matrix12d = Eigen::Matrix<double, 12, 12>;
using Vector12d = Eigen::Matrix<double, 12, 1>;

Vector12d NormalizingScales(const NoiseScale& s) {
  Vector12d d;
  d << Eigen::Vector3d::Constant(s.rotation_rad), Eigen::Vector3d::Constant(s.translation),
      Eigen::Vector3d::Constant(s.rotation_rad), Eigen::Vector3d::Constant(s.translation);
  return d;  // theta_n = theta / d
}

// The design state: C = (F_n + prior I)^-1 and the rank-6 updates on it.
class Design {
 public:
  Design(const Matrix12d& information_n, double prior) {
    const Matrix12d F = information_n + prior * Matrix12d::Identity();
    C_ = Eigen::LLT<Matrix12d>(F).solve(Matrix12d::Identity());
    C_ = (0.5 * (C_ + C_.transpose())).eval();
  }

  // The criterion's gain from adding G (positive is better): the fall of
  // tr(C) (A) or the rise of log det F (D).
  double Gain(const Matrix6x12d& G, PlanCriterion criterion) const {
    const Matrix6x12d U = G * C_;
    Matrix6d M = Matrix6d::Identity();
    M.noalias() += U * G.transpose();
    const Eigen::LLT<Matrix6d> llt(M);
    if (criterion == PlanCriterion::kD) {
      return 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    }
    return llt.matrixL().solve(U).squaredNorm();
  }
  // The loss from removing G (a station of the design), same units as Gain.
  double Loss(const Matrix6x12d& G, PlanCriterion criterion) const {
    const Matrix6x12d U = G * C_;
    Matrix6d M = Matrix6d::Identity();
    M.noalias() -= U * G.transpose();
    const Eigen::LLT<Matrix6d> llt(M);
    if (criterion == PlanCriterion::kD) {
      return -2.0 * llt.matrixLLT().diagonal().array().log().sum();
    }
    return llt.matrixL().solve(U).squaredNorm();
  }
  void Add(const Matrix6x12d& G, double sign = 1.0) {
    const Matrix6x12d U = G * C_;
    Matrix6d M = Matrix6d::Identity();
    M.noalias() += sign * (U * G.transpose());
    C_.noalias() -= sign * (U.transpose() * Eigen::LLT<Matrix6d>(M).solve(U));
    C_ = (0.5 * (C_ + C_.transpose())).eval();
  }
  void Remove(const Matrix6x12d& G) { Add(G, -1.0); }
  double Trace() const { return C_.trace(); }

 private:
  Matrix12d C_;
};

// The best candidate not yet chosen for `design`; -1 when none.
int BestCandidate(const Design& design, const std::vector<Matrix6x12d>& G,
                  const std::vector<char>& chosen, PlanCriterion criterion, double* gain) {
  int best = -1;
  double best_gain = -std::numeric_limits<double>::infinity();
  for (size_t c = 0; c < G.size(); ++c) {
    if (chosen[c]) continue;
    const double g = design.Gain(G[c], criterion);
    if (g > best_gain) {
      best_gain = g;
      best = static_cast<int>(c);
    }
  }
  *gain = best_gain;
  return best;
}

// Greedy selection of `count` of the candidates (indices into G).
std::vector<int> Greedy(const Matrix12d& F0n, double prior, const std::vector<Matrix6x12d>& G,
                        int count, PlanCriterion criterion) {
  Design design(F0n, prior);
  std::vector<char> chosen(G.size(), 0);
  std::vector<int> order;
  for (int k = 0; k < count; ++k) {
    double gain = 0.0;
    const int c = BestCandidate(design, G, chosen, criterion, &gain);
    if (c < 0) break;
    chosen[c] = 1;
    order.push_back(c);
    design.Add(G[c]);
  }
  return order;
}

double PoseDistance(const Rigid3& a, const Rigid3& b, double length) {
  const double angle = LogSO3(a.rotation.transpose() * b.rotation).norm();
  return (a.translation - b.translation).norm() / length + angle;
}

// The traces of the four 3 x 3 blocks (w_X, v_X, w_Z, v_Z) of the
// covariance of F0 plus the set's terms; nullopt when singular.
std::optional<Eigen::Vector4d> BlockTraces(const std::vector<Matrix6x12d>& G_raw, const Matrix12d& F0,
                                           const std::vector<int>& set) {
  Matrix12d F = F0;
  for (int c : set) F.noalias() += G_raw[c].transpose() * G_raw[c];
  const InformationInverse<12> inverse = InvertInformation<12>(F);
  if (inverse.singular) return std::nullopt;
  Eigen::Vector4d t;
  for (int b = 0; b < 4; ++b) t(b) = inverse.covariance.block<3, 3>(3 * b, 3 * b).trace();
  return t;
}

// The median block traces over `sets` random sets of `count` distinct
// candidates (seeded); nullopt when most are singular.
std::optional<Eigen::Vector4d> RandomMedianBlocks(const std::vector<Matrix6x12d>& G_raw,
                                                  const Matrix12d& F0, int count, int sets,
                                                  uint64_t seed) {
  Rng rng(seed);
  std::vector<std::vector<double>> blocks(4);
  int singular = 0;
  for (int r = 0; r < sets; ++r) {
    std::vector<int> set;
    std::vector<char> used(G_raw.size(), 0);
    while (static_cast<int>(set.size()) < count) {
      const int c = static_cast<int>(rng.Uniform() * static_cast<double>(G_raw.size()));
      if (used[c]) continue;
      used[c] = 1;
      set.push_back(c);
    }
    const std::optional<Eigen::Vector4d> t = BlockTraces(G_raw, F0, set);
    if (!t) {
      ++singular;
      continue;
    }
    for (int b = 0; b < 4; ++b) blocks[b].push_back((*t)(b));
  }
  if (2 * singular >= sets) return std::nullopt;
  Eigen::Vector4d median;
  for (int b = 0; b < 4; ++b) median(b) = Median(blocks[b]);
  return median;
}

// The design problem at the current (X, Z): every candidate's whitened
// Jacobian G (WhitenPair), the information F0 of the measured pairs, the
// normalizing scales d, and both normalized (G_n = G diag(d), F0_n = diag(d)
// F0 diag(d)).
struct DesignProblem {
  std::vector<Matrix6x12d> G_raw;
  Matrix12d F0;
  Vector12d d;
  std::vector<Matrix6x12d> G;
  Matrix12d F0n;
  double prior = 0.0;

  // tr(C_n) of a set of candidates (the A criterion, on the prior).
  double NormalizedTraceOf(const std::vector<int>& set) const {
    Design design(F0n, prior);
    for (int c : set) design.Add(G[c]);
    return design.Trace();
  }
};

DesignProblem MakeDesignProblem(const PlanInput& input, double prior) {
  DesignProblem p;
  p.prior = prior;
  // The noise-free pair of every candidate at (X, Z): A = Z B X^-1.
  std::vector<PosePair> candidate_pairs(input.candidates.size());
  const Rigid3 flange_from_camera = input.X.Inverse();
  for (size_t c = 0; c < input.candidates.size(); ++c) {
    candidate_pairs[c].B = input.candidates[c];
    candidate_pairs[c].A = input.Z * input.candidates[c] * flange_from_camera;
  }
  p.d = NormalizingScales(NoiseScaleOf(input.noise, CharacteristicLength(candidate_pairs)));
  p.G_raw.resize(candidate_pairs.size());
  p.G.resize(candidate_pairs.size());
  for (size_t c = 0; c < candidate_pairs.size(); ++c) {
    p.G_raw[c] = WhitenPair(candidate_pairs[c], input.X, input.Z, input.noise).jacobian;
    p.G[c] = p.G_raw[c] * p.d.asDiagonal();
  }
  p.F0 = input.pairs.empty() ? Matrix12d::Zero().eval()
                             : InformationMatrix(input.pairs, input.X, input.Z, input.noise);
  p.F0n = p.d.asDiagonal() * p.F0 * p.d.asDiagonal();
  return p;
}

struct Selection {
  std::vector<int> set;     // the chosen candidates
  std::vector<int> greedy;  // the greedy start
  int exchanges = 0;
};

// The candidates the exchange tries (indices into G): the chosen ones and
// the exchange_candidates of highest gain at the design; all when there are
// not many more.
std::vector<int> ExchangeShortlist(const Design& design, const std::vector<Matrix6x12d>& G,
                                   const std::vector<int>& chosen_set, const PlanOptions& options) {
  std::vector<int> shortlist(G.size());
  for (size_t c = 0; c < G.size(); ++c) shortlist[c] = static_cast<int>(c);
  if (options.exchange_passes == 0 || options.exchange_candidates == 0 ||
      G.size() <= static_cast<size_t>(options.exchange_candidates) + chosen_set.size()) {
    return shortlist;
  }
  std::vector<char> chosen(G.size(), 0);
  for (int c : chosen_set) chosen[c] = 1;
  std::vector<std::pair<double, int>> gains;
  for (size_t c = 0; c < G.size(); ++c) {
    if (!chosen[c]) gains.push_back({-design.Gain(G[c], options.criterion), static_cast<int>(c)});
  }
  std::nth_element(gains.begin(), gains.begin() + options.exchange_candidates, gains.end());
  shortlist = chosen_set;
  for (int k = 0; k < options.exchange_candidates; ++k) shortlist.push_back(gains[k].second);
  return shortlist;
}

// The Fedorov exchange over `G` (header): swaps a chosen station for a
// better candidate while one improves the criterion, at most `passes`
// passes. `set` (indices into G) and `design` are updated; returns the
// number of swaps.
int Exchange(const std::vector<Matrix6x12d>& G, int passes, PlanCriterion criterion,
             std::vector<int>* set, Design* design) {
  std::vector<char> in_set(G.size(), 0);
  for (int c : *set) in_set[c] = 1;
  int exchanges = 0;
  for (int pass = 0; pass < passes; ++pass) {
    bool improved = false;
    for (int& s : *set) {
      Design without = *design;
      without.Remove(G[s]);
      double gain = 0.0;
      in_set[s] = 0;
      const int c = BestCandidate(without, G, in_set, criterion, &gain);
      const double own_gain = without.Gain(G[s], criterion);
      if (c >= 0 && c != s && gain > own_gain + 1e-12 * std::max(1.0, std::abs(own_gain))) {
        without.Add(G[c]);
        *design = without;
        s = c;
        in_set[c] = 1;
        ++exchanges;
        improved = true;
      } else {
        in_set[s] = 1;
      }
    }
    if (!improved) break;
  }
  return exchanges;
}

// Greedy start, then the exchange on its shortlist, in the normalization d.
Selection Select(const DesignProblem& problem, const Vector12d& d, const PlanOptions& options) {
  std::vector<Matrix6x12d> G(problem.G_raw.size());
  for (size_t c = 0; c < G.size(); ++c) G[c] = problem.G_raw[c] * d.asDiagonal();
  const Matrix12d F0n = d.asDiagonal() * problem.F0 * d.asDiagonal();
  Selection out;
  out.greedy = Greedy(F0n, options.prior, G, options.count, options.criterion);
  Design design(F0n, options.prior);
  for (int c : out.greedy) design.Add(G[c]);
  const std::vector<int> shortlist = ExchangeShortlist(design, G, out.greedy, options);
  std::vector<Matrix6x12d> G_short;
  for (int c : shortlist) G_short.push_back(G[c]);
  std::vector<int> set_local;  // the chosen set, as indices into the shortlist
  for (int c : out.greedy) {
    set_local.push_back(
        static_cast<int>(std::find(shortlist.begin(), shortlist.end(), c) - shortlist.begin()));
  }
  out.exchanges = Exchange(G_short, options.exchange_passes, options.criterion, &set_local, &design);
  for (int k : set_local) out.set.push_back(shortlist[k]);
  return out;
}

struct GuardedSelection {
  Selection selection;
  int rounds = 0;
  std::optional<Eigen::Vector4d> random_median;  // block traces, when the guard ran
};

// The selection, then the guard against random sets (header): a block worse
// than the random median gets a larger weight, i.e. a smaller normalizing
// scale (tr(D C_n) is the A criterion of the scales d / sqrt(D)).
GuardedSelection SelectWithGuard(const DesignProblem& problem, const PlanOptions& options) {
  GuardedSelection out;
  out.selection = Select(problem, problem.d, options);
  if (options.criterion != PlanCriterion::kA || options.guard_rounds == 0) return out;
  out.random_median =
      RandomMedianBlocks(problem.G_raw, problem.F0, options.count, options.random_sets, options.seed);
  if (!out.random_median) return out;
  const Eigen::Vector4d& median = *out.random_median;
  Eigen::Vector4d weights = Eigen::Vector4d::Ones();
  for (int round = 0; round < options.guard_rounds; ++round) {
    const std::optional<Eigen::Vector4d> blocks = BlockTraces(problem.G_raw, problem.F0, out.selection.set);
    if (!blocks) break;
    bool worse = false;
    for (int b = 0; b < 4; ++b) {
      if ((*blocks)(b) > median(b)) {
        weights(b) *= 2.0 * (*blocks)(b) / median(b);
        worse = true;
      }
    }
    if (!worse) break;
    Vector12d dw = problem.d;
    for (int b = 0; b < 4; ++b) dw.segment<3>(3 * b) /= std::sqrt(weights(b));
    Selection guarded = Select(problem, dw, options);
    guarded.exchanges += out.selection.exchanges;
    guarded.greedy = out.selection.greedy;
    out.selection = guarded;
    ++out.rounds;
  }
  return out;
}

// The set in the greedy order within it: each prefix as good as greedy can
// make it.
std::vector<int> GreedyOrder(const DesignProblem& problem, const std::vector<int>& set,
                             PlanCriterion criterion) {
  std::vector<Matrix6x12d> G_set;
  for (int c : set) G_set.push_back(problem.G[c]);
  std::vector<int> order;
  for (int j : Greedy(problem.F0n, problem.prior, G_set, static_cast<int>(G_set.size()), criterion)) {
    order.push_back(set[j]);
  }
  return order;
}

// Nearest neighbour from `order`'s first station (or from the last
// measured pair) by PoseDistance, L the RMS norm of the chosen flange
// translations.
std::vector<int> NearestNeighbourOrder(const PlanInput& input, std::vector<int> remaining) {
  double length = 0.0;
  for (int c : remaining) length += input.candidates[c].translation.squaredNorm();
  length = std::sqrt(length / static_cast<double>(remaining.size()));
  if (!(length > 0.0)) length = 1.0;
  std::vector<int> path;
  Rigid3 at = input.pairs.empty() ? input.candidates[remaining.front()] : input.pairs.back().B;
  while (!remaining.empty()) {
    size_t best = 0;
    double best_distance = std::numeric_limits<double>::infinity();
    for (size_t j = 0; j < remaining.size(); ++j) {
      const double dist = PoseDistance(at, input.candidates[remaining[j]], length);
      if (dist < best_distance) {
        best_distance = dist;
        best = j;
      }
    }
    path.push_back(remaining[best]);
    at = input.candidates[remaining[best]];
    remaining.erase(remaining.begin() + static_cast<long>(best));
  }
  return path;
}

// The stations in `order` with the expected errors of every prefix, on the
// plain information (no prior).
std::vector<PlannedStation> ExpectedStations(const DesignProblem& problem, const PlanInput& input,
                                             const std::vector<int>& order) {
  std::vector<PlannedStation> out;
  Matrix12d F = problem.F0;
  for (int c : order) {
    F.noalias() += problem.G_raw[c].transpose() * problem.G_raw[c];
    PlannedStation station;
    station.index = c;
    station.base_from_flange = input.candidates[c];
    const StatusOr<Uncertainty> u = UncertaintyFromInformation(F);
    if (u.ok()) station.expected = u.value;
    out.push_back(station);
  }
  return out;
}

Check CheckPlanInput(const PlanInput& input, const PlanOptions& options) {
  Check check = CheckRigid(input.X, "X");
  if (check.ok()) check = CheckRigid(input.Z, "Z");
  if (check.ok()) check = CheckNoise(input.noise);
  if (check.ok() && !HasNoiseScale(input.noise)) {
    check = Failure(Status::kInvalidInput,
                    "noise: the planner needs a noise model with at least one level above zero");
  }
  if (check.ok() && !input.pairs.empty()) check = CheckPairs(input.pairs, 1);
  for (size_t i = 0; check.ok() && i < input.candidates.size(); ++i) {
    check = CheckRigid(input.candidates[i], "candidates[" + std::to_string(i) + "]");
  }
  if (check.ok() && input.candidates.size() < static_cast<size_t>(options.count)) {
    check = Failure(Status::kInvalidInput, "candidates: " + std::to_string(input.candidates.size()) +
                                               " candidates for " + std::to_string(options.count) +
                                               " stations");
  }
  return check;
}

}  // namespace

const char* PlanCriterionToString(PlanCriterion criterion) {
  return criterion == PlanCriterion::kA ? "a" : "d";
}

std::optional<PlanCriterion> StringToPlanCriterion(const std::string& name) {
  if (name == "a" || name == "A") return PlanCriterion::kA;
  if (name == "d" || name == "D") return PlanCriterion::kD;
  return std::nullopt;
}

bool PlanOptions::IsValid(std::string* error) const {
  if (count < 1) {
    *error = "plan options: count must be >= 1";
    return false;
  }
  if (exchange_passes < 0 || exchange_candidates < 0) {
    *error = "plan options: exchange_passes and exchange_candidates must be >= 0";
    return false;
  }
  if (!(prior > 0.0 && prior <= 1e-2)) {
    *error = "plan options: prior must be in (0, 1e-2]";
    return false;
  }
  if (guard_rounds < 0 || random_sets < 1) {
    *error = "plan options: guard_rounds must be >= 0 and random_sets >= 1";
    return false;
  }
  return true;
}

NoiseScale NoiseScaleOf(const NoiseModel& noise, double length) {
  NoiseScale s;
  const double sr = std::hypot(noise.A.rotation_rad, noise.B.rotation_rad);
  const double st = std::hypot(noise.A.translation, noise.B.translation);
  const double L = length > 0.0 ? length : 1.0;
  s.rotation_rad = sr > 0.0 ? sr : (st > 0.0 ? st / L : 1.0);
  s.translation = st > 0.0 ? st : s.rotation_rad * L;
  return s;
}

double NormalizedTrace(const Eigen::Matrix<double, 12, 12>& covariance, const NoiseScale& scale) {
  const Vector12d d = NormalizingScales(scale).cwiseInverse();
  return (d.asDiagonal() * covariance * d.asDiagonal()).trace();
}

StatusOr<Plan> PlanStations(const PlanInput& input, const PlanOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Failure(Status::kInvalidOptions, error);
  if (const Check check = CheckPlanInput(input, options); !check.ok()) return check;

  const DesignProblem problem = MakeDesignProblem(input, options.prior);
  const GuardedSelection selection = SelectWithGuard(problem, options);
  std::vector<int> order = GreedyOrder(problem, selection.selection.set, options.criterion);
  if (options.order_path && order.size() > 1) order = NearestNeighbourOrder(input, order);

  Plan out;
  out.stations = ExpectedStations(problem, input, order);
  out.normalized_trace = problem.NormalizedTraceOf(selection.selection.set);
  out.greedy_normalized_trace = problem.NormalizedTraceOf(selection.selection.greedy);
  out.exchanges = selection.selection.exchanges;
  out.guard_rounds = selection.rounds;
  if (selection.random_median) {
    Eigen::Vector4d rms = selection.random_median->cwiseSqrt();
    rms(0) *= kDegPerRad;
    rms(2) *= kDegPerRad;
    out.random_median_rms = rms;
  }
  return out;
}

}  // namespace axzb
