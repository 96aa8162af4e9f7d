#pragma once
/// Errors shared by all layers.
#include <stdexcept>
#include <string>

namespace dwell {

/// A parameter value that breaks a documented rule. `parameter()` is the
/// parameter's key (as in flags and YAML), so a loader can point at the line
/// that set it; `what()` is the whole one-line message.
class InvalidParameter : public std::invalid_argument {
 public:
  InvalidParameter(std::string parameter, const std::string& message)
      : std::invalid_argument(message), parameter_(std::move(parameter)) {}
  const std::string& parameter() const noexcept { return parameter_; }

 private:
  std::string parameter_;
};

}  // namespace dwell
