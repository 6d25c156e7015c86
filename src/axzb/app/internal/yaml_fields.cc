#include "axzb/app/internal/yaml_fields.h"

#include <cmath>
#include <optional>

#include "axzb/app/internal/text.h"
#include "axzb/app/text_files.h"

namespace axzb::internal {

std::string YamlFields::Path(const std::string& prefix, const std::string& key) {
  return prefix.empty() ? key : prefix + "." + key;
}

Check YamlFields::Error(const std::string& where, const std::string& what) const {
  return InvalidInput(Prefixed(file_, Prefixed(where, what)));
}

Check YamlFields::Unsupported(const std::string& where, const std::string& value,
                              const std::string& known) const {
  return InvalidInput(
      Prefixed(file_, where + " " + Quote(value) + " is not supported (known: " + known + ")"));
}

StatusOr<YAML::Node> YamlFields::LoadMap(const std::string& text, const std::string& expected) const {
  if (text.size() > kMaxDatasetFileBytes) {
    return Error("", "larger than the " + std::to_string(kMaxDatasetFileBytes) +
                         " bytes a data set file may have");
  }
  YAML::Node out;
  try {
    out = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    return Error("", std::string("malformed YAML: ") + e.what());
  }
  if (!out.IsMap()) return Error("", "the top level must be a map of " + expected);
  return out;
}

StatusOr<std::string> YamlFields::Scalar(const YAML::Node& map, const std::string& key,
                                         const std::string& prefix, const std::string& what) const {
  const YAML::Node node = map[key];
  if (!node.IsDefined() || node.IsNull()) {
    return Error(prefix, "missing key '" + key + "' (" + what + ")");
  }
  if (!node.IsScalar()) return Error(Path(prefix, key), "must be " + what);
  return node.Scalar();
}

StatusOr<double> YamlFields::Number(const YAML::Node& map, const std::string& key,
                                    const std::string& prefix) const {
  const StatusOr<std::string> s = Scalar(map, key, prefix, "a number");
  if (!s.ok()) return s.check;
  const std::optional<double> v = ParseDouble(s.value);
  if (!v || !std::isfinite(*v)) {
    return Error(Path(prefix, key), "must be a finite number, got " + Quote(s.value));
  }
  return *v;
}

StatusOr<long long> YamlFields::Integer(const YAML::Node& map, const std::string& key,
                                        const std::string& prefix, long long lo,
                                        long long hi) const {
  const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  const StatusOr<std::string> s = Scalar(map, key, prefix, range);
  if (!s.ok()) return s.check;
  const std::optional<long long> v = ParseInteger(s.value);
  if (!v || *v < lo || *v > hi) {
    return Error(Path(prefix, key), "must be " + range + ", got " + Quote(s.value));
  }
  return *v;
}

}  // namespace axzb::internal
