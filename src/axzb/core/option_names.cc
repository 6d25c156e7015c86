#include "axzb/core/option_names.h"

#include <algorithm>

namespace axzb {

namespace {

std::string CliFlag(std::string option) {
  std::replace(option.begin(), option.end(), '_', '-');
  return "--" + option;
}

}  // namespace

std::string FlagName(const std::string& option, Caller caller) {
  switch (caller) {
    case Caller::kCli: return CliFlag(option);
    case Caller::kPython: return option + "=True";
    case Caller::kCpp: break;
  }
  return option + " = true";
}

std::string OptionWithValue(const std::string& option, const std::string& value, Caller caller,
                            bool quote) {
  const std::string quoted = quote ? "\"" + value + "\"" : value;
  switch (caller) {
    case Caller::kCli: return CliFlag(option) + " " + value;
    case Caller::kPython: return option + "=" + quoted;
    case Caller::kCpp: break;
  }
  return option + " = " + quoted;
}

}  // namespace axzb
