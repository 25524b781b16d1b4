#include "viren/core/CliArgs.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "viren/core/Error.h"

namespace viren {

CliArgs::CliArgs(const std::vector<std::string>& args, const std::set<std::string>& valueOptions,
                 const std::set<std::string>& flags,
                 const std::map<std::string, std::string>& aliases) {
  bool onlyPositional = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    std::string a = args[i];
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
      values_[name].push_back(value);
    } else {
      throw Error("unknown option '" + a + "'");
    }
  }
}

void CliArgs::requirePositional(std::size_t min, std::size_t max, const std::string& what) const {
  if (positional_.size() < min || positional_.size() > max) throw Error("expected " + what);
}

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

double CliArgs::parseNumber(const std::string& text, const std::string& what) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE || !std::isfinite(v))
    throw Error(what + ": '" + text + "' is not a number");
  return v;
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
  if (v != std::floor(v) || std::abs(v) > 9e15)
    throw Error("--" + name + ": '" + required(name) + "' is not an integer");
  return static_cast<std::int64_t>(v);
}

Vec3 CliArgs::parseVec3(const std::string& text, const std::string& what) {
  std::vector<std::string> parts;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) parts.push_back(part);
  if (parts.size() != 3) throw Error(what + ": expected X,Y,Z but got '" + text + "'");
  return {parseNumber(parts[0], what), parseNumber(parts[1], what), parseNumber(parts[2], what)};
}

}  // namespace viren
