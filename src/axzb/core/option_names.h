// Options named in messages in the words of the interface the user called:
// a warning that advises an option says `--invert-B` on the command line,
// `invert_B=True` in Python and `invert_B = true` in C++. Every option of
// the library has one snake_case name (the C++ field, the Python keyword);
// the command-line flag is that name with '-' for '_'.
#ifndef AXZB_CORE_OPTION_NAMES_H_
#define AXZB_CORE_OPTION_NAMES_H_

#include <string>

namespace axzb {

// Who called the library; set by the CLI and the bindings in the options
// they fill, so that messages name options the way the user writes them.
enum class Caller { kCpp, kCli, kPython };

// A boolean option switched on: "--invert-B", "invert_B=True", "invert_B = true".
std::string FlagName(const std::string& option, Caller caller);

// An option with a value: "--intrinsics hold", "intrinsics=\"hold\"",
// "intrinsics = \"hold\"" (numbers unquoted where `quote` is false).
std::string OptionWithValue(const std::string& option, const std::string& value, Caller caller,
                            bool quote = true);

}  // namespace axzb

#endif  // AXZB_CORE_OPTION_NAMES_H_
