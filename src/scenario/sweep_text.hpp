#pragma once
// Text helpers of the sweep files (private to src/scenario): CSV fields and
// lines, exact number parsing, the {:.12g} number form, reading whole files
// and their complete lines. Files are written with sim::WriteFileAtomically.

#include <charconv>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <system_error>
#include <vector>

namespace dwell::scenario::sweep_detail {

/// `s` without leading and trailing spaces and tabs.
std::string Trim(const std::string& s);

/// Splits at commas outside brackets, braces and quotes.
std::vector<std::string> SplitTopLevel(const std::string& text);

/// `value` as one CSV field: quoted (RFC 4180) when it holds a comma, a
/// quote, a line break or leading/trailing blanks.
std::string CsvField(const std::string& value);

/// Splits one CSV line (RFC 4180 quoting). Throws std::invalid_argument on an unterminated quote.
std::vector<std::string> SplitCsv(const std::string& line);

/// The whole of `text` as an integer of type T. Throws std::invalid_argument otherwise.
template <class T>
T ParseInteger(const std::string& text) {
  T value{};
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) throw std::invalid_argument("not an integer: '" + text + "'");
  return value;
}

/// The whole of `text` as a double. Throws std::invalid_argument otherwise.
double ParseDouble(const std::string& text);

/// The number form of every sweep table: {:.12g}.
std::string Number(double value);

/// FNV-1a, 64 bit, as 16 hex digits: a fingerprint of a scenario text.
std::string Fingerprint(const std::string& text);

/// The bytes of `path`. Throws std::runtime_error when it cannot be read.
std::string ReadText(const std::filesystem::path& path);

/// Complete lines of `text` (each ended by '\n', without it); a last line
/// without its newline (a write cut short) is dropped and reported in `truncated`.
std::vector<std::string> CompleteLines(const std::string& text, bool& truncated);

}  // namespace dwell::scenario::sweep_detail
