#include "axzb/app/internal/json_fields.h"

#include <cmath>
#include <cstdint>

#include "axzb/app/internal/text.h"

namespace axzb::internal {

using nlohmann::json;

std::string JsonFields::Path(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

Check JsonFields::Error(const std::string& where, const std::string& what) const {
  return InvalidInput(Prefixed(file_, Prefixed(where, what)));
}

Check JsonFields::Unsupported(const std::string& where, const std::string& value,
                              const std::string& known) const {
  return InvalidInput(
      Prefixed(file_, where + " " + Quote(value) + " is not supported (known: " + known + ")"));
}

Check JsonFields::Wrap(const Check& failure) const { return WithPrefix(file_, failure); }

StatusOr<json> JsonFields::Parse(const std::string& text) const {
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    return Error("", "malformed JSON: " + JsonErrorMessage(e));
  }
}

StatusOr<long long> JsonFields::Integer(const json& object, const char* key,
                                        const std::string& where, long long lo,
                                        long long hi) const {
  const std::string at = Path(where, key);
  const auto it = object.find(key);
  const std::string range = "an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
  if (it == object.end()) return Error(at, "missing (" + range + ")");
  long long v = 0;
  if (it->is_number_unsigned()) {
    const uint64_t u = it->get<uint64_t>();
    if (u > static_cast<uint64_t>(hi)) return Error(at, "must be " + range);
    v = static_cast<long long>(u);
  } else if (it->is_number_integer()) {
    v = it->get<int64_t>();
  } else {
    return Error(at, "must be " + range + ", got " + std::string(it->type_name()));
  }
  if (v < lo || v > hi) return Error(at, "must be " + range + ", got " + std::to_string(v));
  return v;
}

StatusOr<double> JsonFields::Number(const json& object, const char* key,
                                    const std::string& where) const {
  const std::string at = Path(where, key);
  const auto it = object.find(key);
  if (it == object.end()) return Error(at, "missing (a number)");
  if (!it->is_number()) return Error(at, "must be a number, got " + std::string(it->type_name()));
  const double v = it->get<double>();
  if (!std::isfinite(v)) return Error(at, "must be a finite number");
  return v;
}

StatusOr<std::string> JsonFields::String(const json& object, const char* key,
                                         const std::string& where, const std::string& what) const {
  const std::string at = Path(where, key);
  const auto it = object.find(key);
  if (it == object.end()) return Error(at, "missing (" + what + ")");
  if (!it->is_string()) {
    return Error(at, "must be " + what + ", got " + std::string(it->type_name()));
  }
  return it->get<std::string>();
}

std::string JsonErrorMessage(const json::exception& e) {
  std::string what = e.what();
  const size_t bracket = what.find("] ");
  if (what.rfind("[json.exception", 0) == 0 && bracket != std::string::npos) {
    what = what.substr(bracket + 2);
  }
  return what;
}

}  // namespace axzb::internal
