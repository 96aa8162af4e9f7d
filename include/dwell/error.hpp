#pragma once
/// Errors shared by all layers.
#include <cstdio>
#include <stdexcept>
#include <string>
#include <string_view>

namespace dwell {

/// `text` as one printable line: a control character (a newline or tab in a
/// quoted YAML key, yaml-cpp's message naming a bad escape) is written as its
/// C escape (\n, \t, \xNN), so a message that echoes user input stays one line.
inline std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u >= 0x20 && u != 0x7f) {
      out += c;
    } else if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else {
      char escaped[5];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", u);
      out += escaped;
    }
  }
  return out;
}

/// A parameter value that breaks a documented rule. `parameter()` is the
/// parameter's key (as in flags and YAML), so a loader can point at the line
/// that set it; `what()` is the whole message, one line by construction (OneLine).
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string parameter, const std::string& message)
      : std::invalid_argument(OneLine(message)), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace dwell
