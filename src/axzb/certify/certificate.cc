#include "axzb/certify/certificate.h"

#include <chrono>
#include <cmath>
#include <string>

#include "axzb/certify/internal/core.h"
#include "axzb/certify/internal/dual_bound.h"
#include "axzb/certify/internal/local_refine.h"
#include "axzb/certify/internal/reduced_cost.h"
#include "axzb/certify/internal/relaxation.h"
#include "axzb/certify/internal/rotation_constraints.h"
#include "axzb/core/so3.h"
#include "axzb/core/validate.h"
#include "axzb/model/noise.h"

namespace axzb {

bool CertifyOptions::IsValid(std::string* error) const {
  if (!(relative_gap > 0.0 && relative_gap <= 1e-2)) {
    *error = "certify: relative_gap must be in (0, 0.01]";
    return false;
  }
  if (refine_iterations < 0) {
    *error = "certify: refine_iterations must be >= 0";
    return false;
  }
  if (sdp_iterations < 1) {
    *error = "certify: sdp_iterations must be at least 1";
    return false;
  }
  if (!(sdp_tolerance > 0.0 && sdp_tolerance < 1e-3)) {
    *error = "certify: sdp_tolerance must be in (0, 1e-3)";
    return false;
  }
  return true;
}

const char* CertificateSourceToString(CertificateSource source) {
  switch (source) {
    case CertificateSource::kCandidate: return "candidate";
    case CertificateSource::kRelaxation: return "relaxation";
  }
  return "";
}

ChordalWeights ChordalWeightsOf(const Problem& problem, const Rigid3& X, const Rigid3& Z) {
  const std::optional<NoiseModel> given = GivenNoise(problem);
  const NoiseModel noise = FloorNoise(given ? *given : EstimateNoise(problem.pairs, X, Z),
                                      CharacteristicLength(problem.pairs));
  ChordalWeights w;
  w.rotation = 1.0 / (noise.A.rotation_rad * noise.A.rotation_rad +
                      noise.B.rotation_rad * noise.B.rotation_rad);
  w.translation = 1.0 / (noise.A.translation * noise.A.translation +
                         noise.B.translation * noise.B.translation);
  w.estimated = !given.has_value();
  return w;
}

double ChordalObjective(const ChordalProblem& problem, const std::vector<Rigid3>& X,
                        const std::vector<Rigid3>& Z) {
  double sum = 0.0;
  for (const ChordalTerm& term : problem.terms) {
    const Rigid3& x = X[term.x];
    const Rigid3& z = Z[term.z];
    sum += term.rotation_weight *
           (term.A.rotation * x.rotation - z.rotation * term.B.rotation).squaredNorm();
    sum += term.translation_weight * (term.A.rotation * x.translation + term.A.translation -
                                      z.rotation * term.B.translation - z.translation)
                                         .squaredNorm();
  }
  return sum;
}

namespace {

Check CheckCandidate(const std::vector<Rigid3>& poses, int count, const char* name) {
  if (static_cast<int>(poses.size()) != count) {
    return Check::Fail(Status::kInvalidInput, std::string("certify: the candidate has ") +
                                                  std::to_string(poses.size()) + " " + name +
                                                  " for " + std::to_string(count) + " unknowns");
  }
  for (size_t k = 0; k < poses.size(); ++k) {
    const Check check = CheckRigid(poses[k], std::string("candidate ") + name + "[" + std::to_string(k) + "]");
    if (!check.ok()) return check;
  }
  return Check::Ok();
}

Check CheckChordal(const ChordalProblem& problem) {
  if (problem.num_x < 1 || problem.num_z < 1) {
    return Check::Fail(Status::kInvalidInput, "certify: at least one X and one Z");
  }
  std::vector<bool> used_x(problem.num_x, false), used_z(problem.num_z, false);
  for (size_t i = 0; i < problem.terms.size(); ++i) {
    const ChordalTerm& t = problem.terms[i];
    const std::string where = "terms[" + std::to_string(i) + "]";
    if (t.x < 0 || t.x >= problem.num_x || t.z < 0 || t.z >= problem.num_z) {
      return Check::Fail(Status::kInvalidInput, where + ": an X or Z index out of range");
    }
    if (!(std::isfinite(t.rotation_weight) && t.rotation_weight > 0.0 &&
          std::isfinite(t.translation_weight) && t.translation_weight > 0.0)) {
      return Check::Fail(Status::kInvalidInput, where + ": weights must be finite and > 0");
    }
    for (const Check& c : {CheckRigid(t.A, where + ".A"), CheckRigid(t.B, where + ".B")}) {
      if (!c.ok()) return c;
    }
    used_x[t.x] = used_z[t.z] = true;
  }
  for (int k = 0; k < problem.num_x; ++k) {
    if (!used_x[k]) return Check::Fail(Status::kInvalidInput, "certify: X[" + std::to_string(k) + "] is in no term");
  }
  for (int k = 0; k < problem.num_z; ++k) {
    if (!used_z[k]) return Check::Fail(Status::kInvalidInput, "certify: Z[" + std::to_string(k) + "] is in no term");
  }
  return Check::Ok();
}

Check CheckSingle(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                  const CertifyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  Check check = CheckProblem(problem, kCertifyMinPairs, 1e-7);
  if (check.ok()) check = CheckRigid(X0, "candidate X");
  if (check.ok()) check = CheckRigid(Z0, "candidate Z");
  return check;
}

}  // namespace

StatusOr<ChordalCertificate> internal::CertifyChordalCore(const ChordalProblem& problem,
                                                          const std::vector<Rigid3>& X0,
                                                          const std::vector<Rigid3>& Z0,
                                                          const CertifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const StatusOr<ReducedCost> reduced = ReduceTranslations(problem);
  if (!reduced.ok()) return reduced.check;
  const ReducedCost& cost = reduced.value;
  const int K = cost.num_rotations();
  const std::vector<SparseSymmetric> constraints = RotationConstraints(K);

  ChordalCertificate out;
  CertificateDetails& details = out.details;
  details.candidate_objective = ChordalObjective(problem, X0, Z0);
  std::vector<Eigen::Matrix3d> rotations;
  for (const Rigid3& x : X0) rotations.push_back(x.rotation);
  for (const Rigid3& z : Z0) rotations.push_back(z.rotation);

  // Fast path (step 4): the candidate's local minimum.
  const RotationLocalMinimum local = RefineRotations(cost.Q, rotations, options.refine_iterations);
  details.refine_iterations = local.iterations;
  internal::Unknowns best = WithTranslations(cost, local.rotations);
  out.objective = ChordalObjective(problem, best.X, best.Z);
  details.refined_objective = out.objective;
  const FastCertificate fast = CertifyLocalMinimum(cost, constraints, local.rotations, out.objective, options);
  details.fast_lower_bound = fast.bound.lower_bound;
  details.fast_min_eigenvalue = fast.bound.min_eigenvalue;
  details.fast_certified = WithinGap(out.objective, fast.bound.lower_bound, options.relative_gap);
  details.multiplier_iterations = fast.sdp_iterations;
  out.lower_bound = fast.bound.lower_bound;

  // Slow path (step 5): the relaxation, its rounded solution refined and
  // certified in turn. Every bound holds for all X, Z: the best one counts.
  if (!details.fast_certified && options.solve_relaxation) {
    const Relaxation relaxation = SolveRelaxation(cost, constraints, options);
    details.relaxation_solved = true;
    details.relaxation_lower_bound = relaxation.bound.lower_bound;
    details.relaxation_iterations = relaxation.iterations;
    out.lower_bound = std::max(out.lower_bound, relaxation.bound.lower_bound);
    const RotationLocalMinimum rounded =
        RefineRotations(cost.Q, relaxation.rounded, std::max(options.refine_iterations, 1));
    const internal::Unknowns candidate = WithTranslations(cost, rounded.rotations);
    const double objective = ChordalObjective(problem, candidate.X, candidate.Z);
    if (objective < out.objective) {
      best = candidate;
      out.objective = objective;
      details.source = CertificateSource::kRelaxation;
    }
    if (!WithinGap(out.objective, out.lower_bound, options.relative_gap)) {
      const FastCertificate second =
          CertifyLocalMinimum(cost, constraints, rounded.rotations, objective, options);
      out.lower_bound = std::max(out.lower_bound, second.bound.lower_bound);
    }
  }
  // C is a sum of squares: 0 is a bound too.
  out.lower_bound = std::max(out.lower_bound, 0.0);
  out.X = best.X;
  out.Z = best.Z;
  out.certified = WithinGap(out.objective, out.lower_bound, options.relative_gap);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

StatusOr<Certificate> internal::CertifyCore(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                            const CertifyOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const ChordalWeights weights = ChordalWeightsOf(problem, X0, Z0);
  ChordalProblem chordal;
  for (const PosePair& pair : problem.pairs) {
    chordal.terms.push_back({pair.A, pair.B, 0, 0, weights.rotation, weights.translation});
  }
  const StatusOr<ChordalCertificate> c = CertifyChordalCore(chordal, {X0}, {Z0}, options);
  if (!c.ok()) return c.check;
  Certificate out;
  out.certified = c.value.certified;
  out.objective = c.value.objective;
  out.lower_bound = c.value.lower_bound;
  out.X = c.value.X[0];
  out.Z = c.value.Z[0];
  out.details = c.value.details;
  out.rotation_weight = weights.rotation;
  out.translation_weight = weights.translation;
  out.noise_estimated = weights.estimated;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

StatusOr<Certificate> Certify(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                              const CertifyOptions& options) {
  const Check check = CheckSingle(problem, X0, Z0, options);
  if (!check.ok()) return check;
  return internal::CertifyCore(problem, X0, Z0, options);
}

StatusOr<Certificate> CertifyCandidate(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                       CertifyOptions options) {
  options.solve_relaxation = false;
  return Certify(problem, X0, Z0, options);
}

StatusOr<ChordalCertificate> CertifyChordal(const ChordalProblem& problem, const std::vector<Rigid3>& X0,
                                            const std::vector<Rigid3>& Z0, const CertifyOptions& options) {
  std::string error;
  if (!options.IsValid(&error)) return Check::Fail(Status::kInvalidOptions, error);
  Check check = CheckChordal(problem);
  if (check.ok()) check = CheckCandidate(X0, problem.num_x, "X");
  if (check.ok()) check = CheckCandidate(Z0, problem.num_z, "Z");
  if (!check.ok()) return check;
  return internal::CertifyChordalCore(problem, X0, Z0, options);
}

}  // namespace axzb
