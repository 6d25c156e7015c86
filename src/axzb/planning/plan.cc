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

Check InvalidInput(const std::string& message) { return Check::Fail(Status::kInvalidInput, message); }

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

struct Selection {
  std::vector<int> set;     // the chosen candidates
  std::vector<int> greedy;  // the greedy start
  int exchanges = 0;
};

// Greedy start, then the exchange (header), in the normalization d.
Selection Select(const std::vector<Matrix6x12d>& G_raw, const Matrix12d& F0, const Vector12d& d,
                 const PlanOptions& options) {
  std::vector<Matrix6x12d> G(G_raw.size());
  for (size_t c = 0; c < G.size(); ++c) G[c] = G_raw[c] * d.asDiagonal();
  const Matrix12d F0n = d.asDiagonal() * F0 * d.asDiagonal();
  const std::vector<int> greedy = Greedy(F0n, options.prior, G, options.count, options.criterion);
  std::vector<int> chosen_set = greedy;
  std::vector<char> chosen(G.size(), 0);
  Design design(F0n, options.prior);
  for (int c : chosen_set) {
    chosen[c] = 1;
    design.Add(G[c]);
  }
  // The exchange's shortlist: the chosen stations and the candidates of
  // highest gain at the greedy design (indices into G).
  std::vector<int> shortlist(G.size());
  for (size_t c = 0; c < G.size(); ++c) shortlist[c] = static_cast<int>(c);
  if (options.exchange_passes > 0 && options.exchange_candidates > 0 &&
      G.size() > static_cast<size_t>(options.exchange_candidates) + chosen_set.size()) {
    std::vector<std::pair<double, int>> gains;
    for (size_t c = 0; c < G.size(); ++c) {
      if (!chosen[c]) gains.push_back({-design.Gain(G[c], options.criterion), static_cast<int>(c)});
    }
    std::nth_element(gains.begin(), gains.begin() + options.exchange_candidates, gains.end());
    shortlist = chosen_set;
    for (int k = 0; k < options.exchange_candidates; ++k) shortlist.push_back(gains[k].second);
  }
  std::vector<Matrix6x12d> G_short;
  for (int c : shortlist) G_short.push_back(G[c]);
  std::vector<char> in_set(shortlist.size(), 0);
  std::vector<int> set_local(chosen_set.size());
  for (size_t k = 0; k < chosen_set.size(); ++k) {
    set_local[k] = static_cast<int>(std::find(shortlist.begin(), shortlist.end(), chosen_set[k]) -
                                    shortlist.begin());
    in_set[set_local[k]] = 1;
  }
  int exchanges = 0;
  for (int pass = 0; pass < options.exchange_passes; ++pass) {
    bool improved = false;
    for (size_t k = 0; k < set_local.size(); ++k) {
      const int s = set_local[k];
      Design without = design;
      without.Remove(G_short[s]);
      double gain = 0.0;
      in_set[s] = 0;
      const int c = BestCandidate(without, G_short, in_set, options.criterion, &gain);
      const double own_gain = without.Gain(G_short[s], options.criterion);
      if (c >= 0 && c != s && gain > own_gain + 1e-12 * std::max(1.0, std::abs(own_gain))) {
        without.Add(G_short[c]);
        design = without;
        set_local[k] = c;
        in_set[c] = 1;
        ++exchanges;
        improved = true;
      } else {
        in_set[s] = 1;
      }
    }
    if (!improved) break;
  }
  for (size_t k = 0; k < set_local.size(); ++k) chosen_set[k] = shortlist[set_local[k]];

  Selection out;
  out.set = chosen_set;
  out.greedy = greedy;
  out.exchanges = exchanges;
  return out;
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
  StatusOr<Plan> out;
  std::string error;
  if (!options.IsValid(&error)) {
    out.check = Check::Fail(Status::kInvalidOptions, error);
    return out;
  }
  Check check = CheckRigid(input.X, "X");
  if (check.ok()) check = CheckRigid(input.Z, "Z");
  if (check.ok()) check = CheckNoise(input.noise);
  if (check.ok() && !HasNoiseScale(input.noise)) {
    check = InvalidInput("noise: the planner needs a noise model with at least one level above zero");
  }
  if (check.ok() && !input.pairs.empty()) check = CheckPairs(input.pairs, 1);
  for (size_t i = 0; check.ok() && i < input.candidates.size(); ++i) {
    check = CheckRigid(input.candidates[i], "candidates[" + std::to_string(i) + "]");
  }
  if (check.ok() && input.candidates.size() < static_cast<size_t>(options.count)) {
    check = InvalidInput("candidates: " + std::to_string(input.candidates.size()) +
                    " candidates for " + std::to_string(options.count) + " stations");
  }
  if (!check.ok()) {
    out.check = check;
    return out;
  }

  // The noise-free pair of every candidate at (X, Z), its whitened Jacobian
  // normalized: G_n = G diag(d).
  std::vector<PosePair> candidate_pairs(input.candidates.size());
  const Rigid3 flange_from_camera = input.X.Inverse();
  for (size_t c = 0; c < input.candidates.size(); ++c) {
    candidate_pairs[c].B = input.candidates[c];
    candidate_pairs[c].A = input.Z * input.candidates[c] * flange_from_camera;
  }
  const NoiseScale scale = NoiseScaleOf(input.noise, CharacteristicLength(candidate_pairs));
  const Vector12d d = NormalizingScales(scale);
  std::vector<Matrix6x12d> G_raw(input.candidates.size());
  for (size_t c = 0; c < G_raw.size(); ++c) {
    G_raw[c] = WhitenPair(candidate_pairs[c], input.X, input.Z, input.noise).jacobian;
  }
  const Matrix12d F0 = input.pairs.empty()
                           ? Matrix12d::Zero().eval()
                           : InformationMatrix(input.pairs, input.X, input.Z, input.noise);
  const Matrix12d F0n = d.asDiagonal() * F0 * d.asDiagonal();
  std::vector<Matrix6x12d> G(G_raw.size());
  for (size_t c = 0; c < G.size(); ++c) G[c] = G_raw[c] * d.asDiagonal();
  const auto trace_of = [&](const std::vector<int>& set) {
    Design design(F0n, options.prior);
    for (int c : set) design.Add(G[c]);
    return design.Trace();
  };

  // The selection, then the guard against random sets (header): a block
  // worse than the random median gets a larger weight, i.e. a smaller
  // normalizing scale (tr(D C_n) is the A criterion of the scales d / sqrt(D)).
  Selection selection = Select(G_raw, F0, d, options);
  const double greedy_trace = trace_of(selection.greedy);
  int guard_rounds = 0;
  std::optional<Eigen::Vector4d> random_median;
  if (options.criterion == PlanCriterion::kA && options.guard_rounds > 0) {
    random_median = RandomMedianBlocks(G_raw, F0, options.count, options.random_sets, options.seed);
  }
  if (random_median) {
    Eigen::Vector4d weights = Eigen::Vector4d::Ones();
    for (int round = 0; round < options.guard_rounds; ++round) {
      const std::optional<Eigen::Vector4d> blocks = BlockTraces(G_raw, F0, selection.set);
      if (!blocks) break;
      bool worse = false;
      for (int b = 0; b < 4; ++b) {
        if ((*blocks)(b) > (*random_median)(b)) {
          weights(b) *= 2.0 * (*blocks)(b) / (*random_median)(b);
          worse = true;
        }
      }
      if (!worse) break;
      Vector12d dw = d;
      for (int b = 0; b < 4; ++b) dw.segment<3>(3 * b) /= std::sqrt(weights(b));
      Selection guarded = Select(G_raw, F0, dw, options);
      guarded.exchanges += selection.exchanges;
      guarded.greedy = selection.greedy;
      selection = guarded;
      ++guard_rounds;
    }
  }
  std::vector<int> chosen_set = selection.set;
  const int exchanges = selection.exchanges;

  // The visiting order: greedy within the set, or nearest neighbour.
  std::vector<int> order;
  {
    std::vector<Matrix6x12d> G_set;
    for (int c : chosen_set) G_set.push_back(G[c]);
    const std::vector<int> local =
        Greedy(F0n, options.prior, G_set, static_cast<int>(G_set.size()), options.criterion);
    for (int j : local) order.push_back(chosen_set[j]);
  }
  if (options.order_path && order.size() > 1) {
    double length = 0.0;
    for (int c : order) length += input.candidates[c].translation.squaredNorm();
    length = std::sqrt(length / static_cast<double>(order.size()));
    if (!(length > 0.0)) length = 1.0;
    std::vector<int> remaining = order;
    std::vector<int> path;
    Rigid3 at = input.pairs.empty() ? input.candidates[order.front()] : input.pairs.back().B;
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
    order = path;
  }

  // The expected errors of every prefix, on the plain information (no prior).
  Matrix12d F = F0;
  for (int c : order) {
    F.noalias() += G_raw[c].transpose() * G_raw[c];
    PlannedStation station;
    station.index = c;
    station.base_from_flange = input.candidates[c];
    const StatusOr<Uncertainty> u = UncertaintyFromInformation(F);
    if (u.ok()) station.expected = u.value;
    out.value.stations.push_back(station);
  }
  out.value.normalized_trace = trace_of(chosen_set);
  out.value.greedy_normalized_trace = greedy_trace;
  out.value.exchanges = exchanges;
  out.value.guard_rounds = guard_rounds;
  if (random_median) out.value.random_median_rms = random_median->cwiseSqrt();
  if (out.value.random_median_rms) {
    (*out.value.random_median_rms)(0) *= kDegPerRad;
    (*out.value.random_median_rms)(2) *= kDegPerRad;
  }
  return out;
}

}  // namespace axzb
