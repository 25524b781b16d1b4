#include "viren/io/HeaderText.h"

#include <charconv>
#include <cmath>
#include <limits>
#include <system_error>

#include "viren/core/Error.h"

namespace viren::io {

// ---------------------------------------------------------------------------------------------
// Text
// ---------------------------------------------------------------------------------------------

bool isWhitespace(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

std::string trim(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && isWhitespace(s[b])) ++b;
  while (e > b && isWhitespace(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string trimPadding(std::string_view s) {
  auto padding = [](char c) { return c == '\0' || isWhitespace(c); };
  std::size_t b = 0, e = s.size();
  while (b < e && padding(s[b])) ++b;
  while (e > b && padding(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

std::string toLower(std::string_view s) {
  std::string out(s);
  for (char& c : out)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return out;
}

std::vector<std::string> splitWhitespace(std::string_view s) {
  std::vector<std::string> parts;
  std::size_t i = 0;
  while (i < s.size()) {
    while (i < s.size() && isWhitespace(s[i])) ++i;
    const std::size_t b = i;
    while (i < s.size() && !isWhitespace(s[i])) ++i;
    if (i > b) parts.emplace_back(s.substr(b, i - b));
  }
  return parts;
}

// Empty parts are kept: the DICOM value 1\\2 holds an empty middle value, which the callers
// must see to reject.
std::vector<std::string> split(std::string_view s, char separator) {
  std::vector<std::string> parts;
  std::size_t b = 0;
  for (std::size_t i = 0; i <= s.size(); ++i) {
    if (i == s.size() || s[i] == separator) {
      parts.emplace_back(s.substr(b, i - b));
      b = i + 1;
    }
  }
  return parts;
}

// A leading '+' is allowed in header numbers but rejected by from_chars, so it is stripped
// first. The whole trimmed string must be the number: "1.5mm" is not 1.5.
std::optional<double> parseDouble(std::string_view s) {
  std::string t = trim(s);
  std::string_view v(t);
  if (!v.empty() && v[0] == '+') v.remove_prefix(1);
  if (v.empty()) return std::nullopt;
  double d = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), d);
  if (ptr != v.data() + v.size()) return std::nullopt;
  if (ec == std::errc::result_out_of_range) {
    // from_chars reports over/underflow without a value; treat as infinity / zero.
    const bool negative = v[0] == '-';
    const bool tiny =
        v.find("e-") != std::string_view::npos || v.find("E-") != std::string_view::npos;
    if (tiny) return 0.0;
    return negative ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
  }
  if (ec != std::errc()) return std::nullopt;
  return d;
}

// Out-of-range values fail (no saturation): a size of 99999999999999999999 is an error, not
// INT64_MAX.
std::optional<std::int64_t> parseInt(std::string_view s) {
  std::string t = trim(s);
  std::string_view v(t);
  if (!v.empty() && v[0] == '+') v.remove_prefix(1);
  if (v.empty()) return std::nullopt;
  std::int64_t n = 0;
  const auto [ptr, ec] = std::from_chars(v.data(), v.data() + v.size(), n);
  if (ec != std::errc() || ptr != v.data() + v.size()) return std::nullopt;
  return n;
}

std::string formatDouble(double v) {
  if (v == 0) return "0";  // also turns -0 into 0
  char buf[64];
  // Shortest representation that reads back exactly; locale independent (Qt sets LC_NUMERIC).
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), v);
  if (ec != std::errc()) return "0";
  return std::string(buf, ptr);
}

std::string formatFixed(double v, int decimals) {
  char buf[400];  // a double has at most 309 digits before the point
  const auto [ptr, ec] =
      std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed, decimals);
  return ec == std::errc() ? std::string(buf, ptr) : formatDouble(v);
}

// Decimal units (1000, not 1024). The NaN/negative case guards callers that compute a size
// from header fields.
std::string humanBytes(double bytes) {
  static const char* units[] = {"bytes", "KB", "MB", "GB", "TB", "PB", "EB"};
  if (!(bytes >= 0) || !std::isfinite(bytes)) return "an impossible size";
  if (bytes < 1000) return std::to_string(static_cast<long long>(bytes)) + " bytes";
  int u = 0;
  while (bytes >= 1000 && u < 6) {
    bytes /= 1000;
    ++u;
  }
  char buf[32];
  const auto [ptr, ec] = std::to_chars(buf, buf + sizeof(buf), bytes, std::chars_format::fixed, 1);
  std::string num = ec == std::errc() ? std::string(buf, ptr) : "?";
  if (u == 6 && bytes >= 1000) num = "more than 1000.0";
  return num + " " + units[u];
}

std::string printable(std::string_view s, std::size_t maxChars) {
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < maxChars; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    out += (c >= 32 && c < 127) ? static_cast<char>(c) : '?';
  }
  if (s.size() > maxChars) out += "...";
  return out;
}

// Used for vector fields (MetaImage's ElementSpacing, Offset, TransformMatrix) where a count
// other than expected means a malformed header, not a value to pad or truncate.
std::vector<double> parseNumbers(std::string_view s, std::size_t n, const std::string& field) {
  const auto parts = splitWhitespace(s);
  if (parts.size() != n)
    throw IoError(field + " needs " + std::to_string(n) + " numbers, found " +
                  std::to_string(parts.size()) + " ('" + trim(printable(s, 200)) + "')");
  std::vector<double> out;
  out.reserve(n);
  for (const auto& p : parts) {
    auto d = parseDouble(p);
    if (!d) throw IoError(field + ": '" + printable(p, 60) + "' is not a number");
    out.push_back(*d);
  }
  return out;
}

}  // namespace viren::io
