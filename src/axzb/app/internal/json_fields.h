// Field access on a parsed JSON document for the app layer's readers, with
// the one message convention of internal/text.h: "<file>: <where>: <what>",
// `where` JSON-style and 0-based ("stations[4].robot"). Internal, not
// installed.
#ifndef AXZB_APP_INTERNAL_JSON_FIELDS_H_
#define AXZB_APP_INTERNAL_JSON_FIELDS_H_

#include <string>

#include <nlohmann/json.hpp>

#include "axzb/core/status.h"

namespace axzb::internal {

class JsonFields {
 public:
  // `file` starts every message; empty: messages start with `where` (the
  // caller names the file, as calibrate's reader leaves it to the CLI).
  explicit JsonFields(std::string file) : file_(std::move(file)) {}

  const std::string& file() const { return file_; }

  // "<where>.<key>", or `key` alone at the top level.
  static std::string Path(const std::string& where, const std::string& key);

  // "<file>: <where>: <what>" (`where` may be empty).
  Check Error(const std::string& where, const std::string& what) const;
  // "<file>: <where> '<value>' is not supported (known: <known>)".
  Check Unsupported(const std::string& where, const std::string& value,
                    const std::string& known) const;
  // A lower layer's failure with the file in front.
  Check Wrap(const Check& failure) const;

  // The document `text`; "<file>: malformed JSON: <nlohmann's reason>".
  StatusOr<nlohmann::json> Parse(const std::string& text) const;

  // object[key] as an integer in [lo, hi]: "missing (an integer from lo to
  // hi)", "must be an integer from lo to hi, got string".
  StatusOr<long long> Integer(const nlohmann::json& object, const char* key,
                              const std::string& where, long long lo, long long hi) const;
  // object[key] as a finite number.
  StatusOr<double> Number(const nlohmann::json& object, const char* key,
                          const std::string& where) const;
  // object[key] as a string; `what` describes it ("a path to an image").
  StatusOr<std::string> String(const nlohmann::json& object, const char* key,
                               const std::string& where, const std::string& what) const;

 private:
  std::string file_;
};

// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string JsonErrorMessage(const nlohmann::json::exception& e);

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_JSON_FIELDS_H_
