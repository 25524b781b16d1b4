#include "viren/core/CliArgs.h"

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <sstream>

#include <ostream>
#include "viren/core/AtomicFile.h"
#include "viren/core/CliCommand.h"
#include "viren/core/Error.h"
#include "viren/core/ModuleInterface.h"
#include "viren/core/VolumeIO.h"

namespace viren {

// A small getopt-like parser: options must be declared (as a flag or as taking a value), so
// a typo is an error instead of being silently ignored. "--name value" and "--name=value"
// are both accepted; "--" ends the options.
CliArgs::CliArgs(const std::vector<std::string>& args, const std::set<std::string>& valueOptions,
                 const std::set<std::string>& flags,
                 const std::map<std::string, std::string>& aliases) {
  bool onlyPositional = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
    // A lone "-" is positional too (the usual name for standard input/output).
    if (onlyPositional || a.size() < 2 || a[0] != '-' ||
        (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.')) {
      positional_.push_back(a);  // negative numbers are values, not options
      continue;
    }
    if (a == "--") {
      onlyPositional = true;
      continue;
    }
    std::string name, value;
    bool hasValue = false;
    // Short forms ("-o") exist only as declared aliases of long options.
    if (auto al = aliases.find(a); al != aliases.end()) {
      name = al->second;
    } else if (a.rfind("--", 0) == 0) {
      name = a.substr(2);
      if (auto eq = name.find('='); eq != std::string::npos) {
        value = name.substr(eq + 1);
        name = name.substr(0, eq);
        hasValue = true;
      }
    } else {
      throw Error("unknown option '" + a + "'");
    }
    if (flags.count(name)) {
      if (hasValue) throw Error("option --" + name + " takes no value");
      flags_.insert(name);
    } else if (valueOptions.count(name)) {
      if (!hasValue) {
        if (i + 1 >= args.size()) throw Error("option --" + name + " needs a value");
        value = args[++i];
      }
      // Repeated options are kept in order: value() takes the last one (a later option overrides
      // an earlier one), values() gets them all (for options meant to repeat).
      values_[name].push_back(value);
    } else {
      throw Error("unknown option '" + a + "'");
    }
  }
}

void CliArgs::requirePositional(std::size_t min, std::size_t max, const std::string& what) const {
  if (positional_.size() < min || positional_.size() > max) throw Error("expected " + what);
}

// The last occurrence wins, as in value().
std::string CliArgs::required(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) throw Error("missing required option --" + name);
  return it->second.back();
}

std::string CliArgs::value(const std::string& name, const std::string& fallback) const {
  auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.back();
}

std::vector<std::string> CliArgs::values(const std::string& name) const {
  auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

// Stricter than strtod alone: the whole text must be the number (no trailing unit or
// garbage, no leading space), and NaN, infinity and out-of-range values are refused with a
// message that says which, since each would otherwise flow silently into a computation.
double CliArgs::parseNumber(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || std::isspace(static_cast<unsigned char>(text[0])) ||
      end != text.c_str() + text.size())
    throw Error(what + ": '" + text + "' is not a number");
  if (std::isnan(v)) throw Error(what + ": '" + text + "' is not a number (NaN is not accepted)");
  // On overflow strtod returns +-HUGE_VAL with ERANGE; on underflow a tiny value with ERANGE.
  // The magnitude tells the two apart.
  if (errno == ERANGE && std::fabs(v) > 1)
    throw Error(what + ": '" + text + "' is too large to represent (above about 1.8e308)");
  if (std::isinf(v))
    throw Error(what + ": '" + text + "' is not a finite number (infinity is not accepted)");
  if (errno == ERANGE)  // underflow: below about 2.2e-308 in magnitude
    throw Error(what + ": '" + text + "' is too small to represent (use 0 or a larger number)");
  return v;
}

// Parses "256x256x128"-style sizes: exactly `count` unsigned decimal integers joined by
// `separator`, each within [min, max]. No signs, spaces or exponents, so "1e3" or "-1" are
// refused rather than misread.
std::string CliArgs::lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

std::vector<std::int64_t> CliArgs::parseSize(const std::string& text, const std::string& what,
                                             std::size_t count, char separator, std::int64_t min,
                                             std::int64_t max) {
  std::string example;
  for (std::size_t i = 0; i < count; ++i) example += (i ? std::string(1, separator) : "") + "256";
  const std::string form = std::to_string(count) + " whole numbers joined by '" +
                           std::string(1, separator) + "', e.g. " + example;
  std::vector<std::int64_t> out;
  std::size_t pos = 0;
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t stop = i + 1 < count ? text.find(separator, pos) : text.size();
    if (stop == std::string::npos) break;
    const std::string part = text.substr(pos, stop - pos);
    if (part.empty() || part.find_first_not_of("0123456789") != std::string::npos)
      throw Error(what + ": '" + text + "' is not " + form);
    // Leading zeros are skipped so the digit count measures the magnitude; more than 18
    // significant digits could overflow stoll, and such a value is above any sensible max
    // anyway, so it is clamped to int64 max and reported as out of range below.
    const std::size_t digits = part.find_first_not_of('0');
    const std::int64_t v = digits == std::string::npos ? 0
                           : part.size() - digits > 18 ? std::numeric_limits<std::int64_t>::max()
                                                       : std::stoll(part.substr(digits));
    if (v < min || v > max)
      throw Error(what + ": " + part + " (in '" + text + "') is outside " + std::to_string(min) +
                  ".." + std::to_string(max));
    out.push_back(v);
    pos = stop + 1;
  }
  if (out.size() != count) throw Error(what + ": '" + text + "' is not " + form);
  return out;
}

double CliArgs::number(const std::string& name, double fallback) const {
  return has(name) ? parseNumber(required(name), "--" + name) : fallback;
}

double CliArgs::requiredNumber(const std::string& name) const {
  return parseNumber(required(name), "--" + name);
}

std::int64_t CliArgs::integer(const std::string& name, std::int64_t fallback) const {
  if (!has(name)) return fallback;
  const double v = parseNumber(required(name), "--" + name);
  // Parsed as a double so "1e3" works; above about 2^53 (9.007e15) doubles no longer hold every
  // integer exactly.
  if (v != std::floor(v) || std::abs(v) > 9e15)
    throw Error("--" + name + ": '" + required(name) + "' is not an integer");
  return static_cast<std::int64_t>(v);
}

// "X,Y,Z" (world LPS mm for points): each component goes through parseNumber's checks.
Vec3 CliArgs::parseVec3(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (parts.size() != 3) throw Error(what + ": expected X,Y,Z but got '" + text + "'");
  return {parseNumber(parts[0], what), parseNumber(parts[1], what), parseNumber(parts[2], what)};
}

}  // namespace viren

// --- helpers of CliCommand.h (the CLI's shared code lives with its argument parser) ----------

namespace viren {

// Readers put non-fatal problems (e.g. a tolerated oddity of the file) into the metadata's
// "warning" entry; the CLI prints each on its own line on stderr, prefixed like its errors.
void printReadWarnings(CliContext& ctx, const Volume& volume) {
  const auto it = volume.metadata().extra.find("warning");
  if (it == volume.metadata().extra.end() || it->second.empty()) return;
  const std::string prefix =
      "viren-cli" + (ctx.command.empty() ? std::string() : " " + ctx.command) + ": warning: ";
  // Readers join several warnings with "; ".
  const std::string& w = it->second;
  std::size_t pos = 0;
  while (pos <= w.size()) {
    std::size_t stop = w.find("; ", pos);
    if (stop == std::string::npos) stop = w.size();
    if (stop > pos) ctx.err << prefix << w.substr(pos, stop - pos) << "\n";
    // Past the "; " separator; ends the loop after the last part.
    pos = stop + 2;
  }
}

// The outputs are checked against the inputs twice: before reading (the named input, so a
// mistake fails fast) and after, when the reader has said which files it really read
// (a DICOM series' slices, a header's data file), since any of those may be overwritten too.
Volume readInputVolume(CliContext& ctx, const std::string& path, const Progress::Range& progress,
                       const std::vector<std::string>& outputs,
                       const std::vector<std::string>& otherInputs) {
  std::vector<std::string> inputs{path};
  inputs.insert(inputs.end(), otherInputs.begin(), otherInputs.end());
  checkOutputsAgainstInputs(outputs, inputs);
  ReadOptions options;
  options.allowExternalData = ctx.allowExternalData;
  Volume v = readVolume(ctx.modules.readers, path, progress, options);
  for (const auto& f : sourceFilesOf(v)) inputs.push_back(f);
  checkOutputsAgainstInputs(outputs, inputs);
  printReadWarnings(ctx, v);
  return v;
}

std::vector<std::string> volumeOutputs(const CliContext& ctx, const std::string& path) {
  return volumeOutputFiles(ctx.modules.writers, path);
}

}  // namespace viren
