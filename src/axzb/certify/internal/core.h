// The certificate's cores: the public Certify, CertifyCandidate and
// CertifyChordal validate their input once and call these, which trust it
// (valid options, terms or pairs, rigid candidates, observable motion).
// Calibrate calls CertifyCore after its own validation.
#ifndef AXZB_CERTIFY_INTERNAL_CORE_H_
#define AXZB_CERTIFY_INTERNAL_CORE_H_

#include <vector>

#include "axzb/certify/certificate.h"
#include "axzb/core/problem.h"
#include "axzb/core/status.h"

namespace axzb::internal {

StatusOr<ChordalCertificate> CertifyChordalCore(const ChordalProblem& problem,
                                                const std::vector<Rigid3>& X0,
                                                const std::vector<Rigid3>& Z0,
                                                const CertifyOptions& options);

StatusOr<Certificate> CertifyCore(const Problem& problem, const Rigid3& X0, const Rigid3& Z0,
                                  const CertifyOptions& options);

}  // namespace axzb::internal

#endif  // AXZB_CERTIFY_INTERNAL_CORE_H_
