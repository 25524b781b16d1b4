#pragma once
/// \file HeaderText.h
/// Text helpers for the headers VirEn parses (NRRD and MetaImage key/value lines, NIfTI's
/// description fields, DICOM string values): trimming, splitting, locale-independent number
/// parsing and formatting, and quoting header text safely in messages.
///
/// Numbers are parsed and formatted with std::from_chars / std::to_chars, never strtod or
/// printf: a Qt application sets LC_NUMERIC from the environment, where "1.5" would stop at the
/// decimal point.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace viren::io {

/// Largest text header we read (NRRD, MetaImage). Real headers are a few KB.
constexpr std::size_t kMaxHeaderBytes = 16u << 20;

/// Space, tab, CR, LF, FF or VT.
bool isWhitespace(char c);
/// Removes leading and trailing white space (space, tab, CR, LF, FF, VT).
std::string trim(std::string_view s);
/// trim() that also removes NUL bytes at both ends: DICOM pads UIDs to an even length with a
/// NUL, and some writers pad text values with NULs instead of spaces.
std::string trimPadding(std::string_view s);
/// ASCII lower case.
std::string toLower(std::string_view s);
/// Splits on runs of white space; no empty parts.
std::vector<std::string> splitWhitespace(std::string_view s);
/// Splits on one separator character; keeps empty parts.
std::vector<std::string> split(std::string_view s, char separator);
/// Parses a whole string as a number (C locale); nullopt when it is not one. Accepts "nan"/"inf";
/// a value beyond the range of double reads as +-infinity, one too small as 0.
std::optional<double> parseDouble(std::string_view s);
/// Parses a whole string as an integer; nullopt when it is not one or out of range.
std::optional<std::int64_t> parseInt(std::string_view s);
/// Formats a double so that it reads back to the same value (shortest round-trip form).
std::string formatDouble(double v);
/// Formats a double with `decimals` digits after the point ("%.*f", locale independent).
std::string formatFixed(double v, int decimals);
/// "3.6 TB", "512 MB", "4000 bytes".
std::string humanBytes(double bytes);

/// At most `maxChars` of `s` for quoting header text in a message: control and non-ASCII bytes
/// become '?', so binary junk never cuts or garbles an error message.
std::string printable(std::string_view s, std::size_t maxChars = 60);

/// Parses exactly `n` numbers separated by white space; throws IoError naming `field` otherwise.
std::vector<double> parseNumbers(std::string_view s, std::size_t n, const std::string& field);

}  // namespace viren::io
