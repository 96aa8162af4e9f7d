#pragma once
// Small helpers shared by the unit tests: a Vec from a list of numbers, the
// key and one-line message of the InvalidParameter (or other exception) an
// expression throws, and a whole file as a string.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <sstream>
#include <string>
#include <utility>

#include "dwell/error.hpp"
#include "dwell/math/vector.hpp"

namespace dwell::testing {

/// The bytes of the file at `path` ("" when it cannot be read).
inline std::string ReadFile(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

inline Vec MakeVec(std::initializer_list<double> values) {
  Vec v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v(i++) = value;
  return v;
}

/// {key, message} of the exception E (InvalidParameter unless named) that f
/// throws, {"", "<no exception>"} if none. The key is E's parameter() if it
/// has one (InvalidParameter), "" otherwise (e.g. MessageOf<std::invalid_argument>).
/// An exception of another type propagates and fails the test as usual.
template <class E = InvalidParameter, class F>
std::pair<std::string, std::string> MessageOf(F&& f) {
  try {
    f();
  } catch (const E& e) {
    if constexpr (requires { e.parameter(); }) {
      return {e.parameter(), e.what()};
    } else {
      return {"", e.what()};
    }
  }
  return {"", "<no exception>"};
}

/// The message of the InvalidParameter that `make` throws; fails the test
/// unless it names `parameter` and is one line.
template <class F>
std::string InvalidParameterMessage(F&& make, const std::string& parameter) {
  const auto [key, message] = MessageOf(make);
  if (message == "<no exception>") {
    ADD_FAILURE() << "no InvalidParameter for " << parameter;
    return "";
  }
  EXPECT_EQ(key, parameter) << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  return message;
}

}  // namespace dwell::testing
