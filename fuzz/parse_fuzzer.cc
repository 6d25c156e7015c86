// libFuzzer harness for the JSON reader: ParseProblemJson on arbitrary bytes.
// It must return (no crash, hang or sanitizer report); an error must be a
// one-line message; a problem it accepts must pass the validators it claims
// to apply (validate.h).
#include <cstddef>
#include <cstdint>
#include <string>

#include "axzb/app/pose_json.h"
#include "axzb/core/validate.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace axzb;
  const std::string text(reinterpret_cast<const char*>(data), size);
  const StatusOr<Problem> parsed = ParseProblemJson(text);
  if (!parsed.ok()) {
    fuzz::RequireOneLineMessage(parsed.check.message);
    return 0;
  }
  const Problem& problem = parsed.value;
  const Check pairs = CheckPairs(problem.pairs, 0);
  fuzz::Require(pairs.ok(), "accepted pairs fail CheckPairs: " + pairs.message);
  if (problem.noise) {
    const Check noise = CheckNoise(*problem.noise);
    fuzz::Require(noise.ok(), "accepted noise fails CheckNoise: " + noise.message);
  }
  return 0;
}
