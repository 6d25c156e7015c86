// The app layer's string helpers and its one message convention; internal,
// not installed.
//
// Every reader's error is a status kInvalidInput with a one-line message
// "<file>: <where>: <what>" (the file left out where the caller names it),
// built by InvalidInput, which folds control characters into spaces so that
// no user's byte breaks the one-line rule.
#ifndef AXZB_APP_INTERNAL_TEXT_H_
#define AXZB_APP_INTERNAL_TEXT_H_

#include <optional>
#include <string>
#include <vector>

#include "axzb/core/status.h"

namespace axzb::internal {

// `message` with newlines, tabs and other line breaks turned into spaces.
std::string OneLine(std::string message);

// kInvalidInput with OneLine(message).
Check InvalidInput(const std::string& message);

// "<prefix>: <message>", or `message` alone for an empty prefix.
std::string Prefixed(const std::string& prefix, const std::string& message);

// A failed check with its message prefixed (a file or key name in front of
// a lower layer's message); the status is kept.
Check WithPrefix(const std::string& prefix, const Check& check);

// A user's string in a message: in single quotes, control bytes escaped
// (\x0a), cut after 80 characters ("...").
std::string Quote(const std::string& s);

// `s` without leading and trailing white space.
std::string Trim(const std::string& s);

bool EndsWith(const std::string& s, const std::string& suffix);

// A decimal number or integer that is the whole string (around white
// space), locale-free; a leading '+' is allowed.
std::optional<double> ParseDouble(const std::string& text);
std::optional<long long> ParseInteger(const std::string& text);

// The white-space separated tokens of `text`.
std::vector<std::string> Tokens(const std::string& text);

// "640 x 480".
std::string Dimensions(int width, int height);

}  // namespace axzb::internal

#endif  // AXZB_APP_INTERNAL_TEXT_H_
