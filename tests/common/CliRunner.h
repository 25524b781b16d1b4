#pragma once
// Runs the built viren-cli with arguments and captures exit code, stdout and stderr: the
// command-line contract tests of every module use it.
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "TestData.h"

namespace viren::test {

struct CliResult {
  int code = -1;
  std::string out;
  std::string err;
};

inline std::string cliPath() { return std::string(VIREN_BINARY_DIR) + "/bin/viren-cli"; }

/// Runs `viren-cli ARGS` (ARGS as one shell-quoted string).
inline CliResult runCli(const std::string& args) {
  CliResult r;
  if (!std::filesystem::exists(cliPath())) {
    r.err = "viren-cli is not built: " + cliPath();
    return r;
  }
  const auto dir = scratchDir("cli_run");
  const std::string errFile = (dir / "stderr.txt").string();
  const std::string cmd = cliPath() + " " + args + " 2>" + errFile;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(errFile);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

}  // namespace viren::test
