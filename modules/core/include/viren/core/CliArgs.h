#pragma once
/// \file CliArgs.h
/// Small argument parser shared by viren-cli commands: positional arguments, `--name value`
/// options (also `--name=value`), repeatable options and flags. Errors throw viren::Error with
/// a message that names the bad argument (the CLI turns it into exit code 2).

#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "viren/core/ImageGeometry.h"

namespace viren {

class CliArgs {
 public:
  /// `valueOptions`: options that take a value (without "--"); `flags`: options without value.
  /// Short aliases like "-o" map to a long name through `aliases`.
  CliArgs(const std::vector<std::string>& args, const std::set<std::string>& valueOptions,
          const std::set<std::string>& flags = {},
          const std::map<std::string, std::string>& aliases = {});

  const std::vector<std::string>& positional() const { return positional_; }
  /// Throws unless there are between `min` and `max` positional arguments.
  void requirePositional(std::size_t min, std::size_t max, const std::string& what) const;

  bool has(const std::string& name) const { return values_.count(name) > 0; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  /// Last value of an option; throws when missing.
  std::string required(const std::string& name) const;
  std::string value(const std::string& name, const std::string& fallback) const;
  std::vector<std::string> values(const std::string& name) const;

  double number(const std::string& name, double fallback) const;
  double requiredNumber(const std::string& name) const;
  std::int64_t integer(const std::string& name, std::int64_t fallback) const;

  /// Parses "X,Y,Z" (three finite numbers).
  static Vec3 parseVec3(const std::string& text, const std::string& what);
  /// Parses a finite number; `what` names it in the error. NaN, infinity and numbers beyond a
  /// double's range ("1e999") are refused with a message that says so.
  static double parseNumber(const std::string& text, const std::string& what);
  /// Parses a size: exactly `count` whole numbers joined by `separator` ("512x512" with 'x',
  /// "128,128,96" with ','), digits only (no sign, spaces, decimals or trailing text), each in
  /// [min, max]. The one size parser of viren-cli and viren (--size); `what` names the option.
  /// The file name's extension with its dot, lower case (".json", ".nrrd"; "" without one):
  /// how a command picks its output's format.
  static std::string lowerExtension(const std::string& path);
  static std::vector<std::int64_t> parseSize(const std::string& text, const std::string& what,
                                             std::size_t count, char separator, std::int64_t min,
                                             std::int64_t max);

 private:
  std::vector<std::string> positional_;
  std::map<std::string, std::vector<std::string>> values_;
  std::set<std::string> flags_;
};

}  // namespace viren
