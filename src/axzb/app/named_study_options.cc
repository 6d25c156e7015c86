#include "axzb/app/named_study_options.h"

#include <optional>

namespace axzb {

StatusOr<StudyOptions> ToStudyOptions(const NamedStudyOptions& named) {
  StudyOptions out;
  auto fail = [](const std::string& message) {
    return Check::Fail(Status::kInvalidOptions, message);
  };
  StudyOptions& o = out;
  o.trials = named.trials;
  o.stations = named.stations;
  o.seed = named.seed;
  o.threads = named.threads;
  if (!named.methods.empty()) {
    o.methods.clear();
    for (const std::string& name : named.methods) {
      const std::optional<Method> method = StringToMethod(name);
      if (!method) return fail("unknown method '" + name + "' (known: " + MethodNames() + ")");
      o.methods.push_back(*method);
    }
  }
  o.cases.clear();
  for (int c : named.cases) o.cases.push_back(static_cast<NoiseCase>(c));
  const std::optional<NoiseDistribution> distribution = StringToNoiseDistribution(named.distribution);
  if (!distribution) {
    return fail("unknown noise distribution '" + named.distribution + "' (known: uniform, gaussian)");
  }
  o.distribution = *distribution;
  std::string error;
  if (!o.IsValid(&error)) return fail(error);
  return out;
}

}  // namespace axzb
