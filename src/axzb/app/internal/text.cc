#include "axzb/app/internal/text.h"

#include <cctype>
#include <charconv>
#include <cstdio>
#include <sstream>
#include <system_error>

namespace axzb::internal {

std::string OneLine(std::string message) {
  for (char& c : message) {
    if (c == '\n' || c == '\r' || c == '\t' || c == '\v' || c == '\f') c = ' ';
  }
  return message;
}

Check InvalidInput(const std::string& message) {
  return Check::Fail(Status::kInvalidInput, OneLine(message));
}

std::string Prefixed(const std::string& prefix, const std::string& message) {
  return prefix.empty() ? message : prefix + ": " + message;
}

Check WithPrefix(const std::string& prefix, const Check& check) {
  return Check::Fail(check.status, OneLine(Prefixed(prefix, check.message)));
}

std::string Quote(const std::string& s) {
  constexpr size_t kMax = 80;
  std::string out = "'";
  for (size_t k = 0; k < s.size(); ++k) {
    if (k == kMax) {
      out += "...";
      break;
    }
    const unsigned char c = static_cast<unsigned char>(s[k]);
    if (c < 0x20 || c == 0x7f) {
      char buffer[8];
      std::snprintf(buffer, sizeof(buffer), "\\x%02x", c);
      out += buffer;
    } else {
      out += static_cast<char>(c);
    }
  }
  return out + "'";
}

std::string Trim(const std::string& s) {
  size_t b = 0, e = s.size();
  while (b < e && std::isspace(static_cast<unsigned char>(s[b]))) ++b;
  while (e > b && std::isspace(static_cast<unsigned char>(s[e - 1]))) --e;
  return s.substr(b, e - b);
}

bool EndsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

namespace {

// The whole of `text` (trimmed, a leading '+' dropped) as a T.
template <typename T>
std::optional<T> ParseWhole(const std::string& text) {
  std::string s = Trim(text);
  if (!s.empty() && s[0] == '+') s.erase(0, 1);
  if (s.empty()) return std::nullopt;
  T v{};
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (ec != std::errc() || end != s.data() + s.size()) return std::nullopt;
  return v;
}

}  // namespace

std::optional<double> ParseDouble(const std::string& text) { return ParseWhole<double>(text); }

std::optional<long long> ParseInteger(const std::string& text) {
  return ParseWhole<long long>(text);
}

std::vector<std::string> Tokens(const std::string& text) {
  std::vector<std::string> tokens;
  std::istringstream in(text);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

std::string Dimensions(int width, int height) {
  return std::to_string(width) + " x " + std::to_string(height);
}

}  // namespace axzb::internal
