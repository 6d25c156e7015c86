// Field access on a yaml-cpp document without its throwing conversions, for
// the readers of industrial_calibration's files (industrial_calibration.h),
// with the one message convention of internal/text.h: "<file>: <where>:
// <what>", "<file>: missing key 'qw' (a number)". Internal, not installed.
#ifndef AXZB_APP_INTERNAL_YAML_FIELDS_H_
#define AXZB_APP_INTERNAL_YAML_FIELDS_H_

#include <string>

#include <yaml-cpp/yaml.h>

#include "axzb/core/status.h"

namespace axzb::internal {

class YamlFields {
 public:
  explicit YamlFields(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  // "<prefix>.<key>", or `key` at the top level.
  static std::string Path(const std::string& prefix, const std::string& key);

  Check Error(const std::string& where, const std::string& what) const;
  Check Unsupported(const std::string& where, const std::string& value,
                    const std::string& known) const;

  // The document: a map (of `expected`, for the message), at most
  // kMaxDatasetFileBytes; "malformed YAML: ..." otherwise.
  StatusOr<YAML::Node> LoadMap(const std::string& text, const std::string& expected) const;

  // map[key] as a scalar string; `what` describes the expected value.
  StatusOr<std::string> Scalar(const YAML::Node& map, const std::string& key,
                               const std::string& prefix, const std::string& what) const;
  StatusOr<double> Number(const YAML::Node& map, const std::string& key,
                          const std::string& prefix) const;
  StatusOr<long long> Integer(const YAML::Node& map, const std::string& key,
                              const std::string& prefix, long long lo, long long hi) const;

 private:
  std::string file_;
};

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_YAML_FIELDS_H_
