#pragma once
/// A text file compiled into the binary (built-in examples and scenarios);
/// see cmake/EmbedFiles.cmake.
#include <string_view>

namespace dwell {
struct EmbeddedFile {
  std::string_view name;  ///< file stem, e.g. "ch4-reset"
  std::string_view text;  ///< the whole file
};
}  // namespace dwell
