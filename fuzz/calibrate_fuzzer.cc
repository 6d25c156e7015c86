// libFuzzer harness for `axzb calibrate` end to end: parse, Calibrate, write.
//
// Input: byte 0 picks the method (byte % AllMethods().size()), byte 1 the
// options (bit 0 invert_A, bit 1 invert_B, bit 2 robust), the rest is the
// JSON input of docs/formats.md. Sizes are bounded so that no input may
// legitimately take long: at most kMaxPairs pairs, mpso with a small swarm
// on one thread, the robust path with at most 100 samples.
// A result that claims ok must be a proper solution (docs/formats.md); an error
// must be a one-line message.
#include <cstddef>
#include <cstdint>
#include <string>

#include "axzb/app/pose_json.h"
#include "axzb/calibration/calibrate.h"
#include "axzb/calibration/solve.h"
#include "fuzz_util.h"

namespace {
constexpr size_t kMaxPairs = 24;
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace axzb;
  if (size < 2) return 0;
  const std::vector<MethodInfo>& methods = AllMethods();
  CalibrateOptions options;
  options.method = methods[data[0] % methods.size()].method;
  options.invert_A = (data[1] & 1) != 0;
  options.invert_B = (data[1] & 2) != 0;
  options.robust = (data[1] & 4) != 0;
  options.robust_options.min_samples = 20;
  options.robust_options.max_samples = 100;
  options.solver.mpso.swarm_size = 6;
  options.solver.mpso.num_swarms = 2;
  options.solver.mpso.max_iterations = 30;
  options.solver.mpso.polish_max_iterations = 20;
  options.solver.mpso.num_threads = 1;

  const std::string text(reinterpret_cast<const char*>(data) + 2, size - 2);
  const StatusOr<Problem> parsed = ParseProblemJson(text);
  if (!parsed.ok()) {
    fuzz::RequireOneLineMessage(parsed.check.message);
    return 0;
  }
  if (parsed.value.pairs.size() > kMaxPairs) return 0;

  const CalibrationReport report = Calibrate(parsed.value, options);
  const CalibrationResult& r = report.result;
  const std::string name = MethodToString(options.method);
  if (!r.ok()) {
    fuzz::RequireOneLineMessage(r.message);
    return 0;
  }
  fuzz::Require(fuzz::IsProperRigid(r.X), name + " returned ok with an improper X");
  fuzz::Require(fuzz::IsProperRigid(r.Z), name + " returned ok with an improper Z");
  fuzz::Require(r.residuals.size() == parsed.value.pairs.size(),
                name + ": one residual per pair");
  if (r.inliers) {
    fuzz::Require(r.inliers->size() == parsed.value.pairs.size(),
                  name + ": one inlier flag per pair");
  }
  const std::string json = ReportToJson(report, options.method);
  fuzz::Require(!json.empty(), name + ": empty report");
  return 0;
}
