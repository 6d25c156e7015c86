#include "axzb/calibration/result.h"

namespace axzb {

std::vector<SummaryField> SummaryFields(const SolverSummary& summary) {
  return std::visit(
      [](const auto& s) -> std::vector<SummaryField> {
        if constexpr (std::is_same_v<std::decay_t<decltype(s)>, std::monostate>) {
          return {};
        } else {
          return s.Fields();
        }
      },
      summary);
}

std::vector<SummaryField> RobustSummary::Fields() const {
  std::vector<SummaryField> fields = {{"robust_inliers", static_cast<double>(inliers)},
                                      {"robust_outliers", static_cast<double>(outliers)},
                                      {"robust_samples", static_cast<double>(samples)},
                                      {"robust_rounds", static_cast<double>(rounds)},
                                      {"robust_threshold", threshold}, {"robust_scale", scale},
                                      {"robust_noise_estimated", noise_estimated ? 1.0 : 0.0}};
  if (noise_estimated) {
    fields.push_back({"robust_rotation_sigma_deg", rotation_sigma_deg});
    fields.push_back({"robust_translation_sigma", translation_sigma});
  }
  return fields;
}

}  // namespace axzb
