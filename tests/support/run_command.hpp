// Runs a shell command for CLI tests and captures its exit code, stdout and stderr.
#pragma once

#include <string>

namespace colloco::test {

struct CommandResult {
  int exitCode = -1;  ///< the exit status, or 128 + signal when killed by a signal
  std::string out;
  std::string err;
};

/// Runs `command` with /bin/sh, stdin from /dev/null.
CommandResult runCommand(const std::string& command);

/// The colloco binary under test (absolute path).
std::string collocoBinary();

/// A fresh empty temporary directory (removed by the OS's tmp cleaning, not by the test).
std::string makeTempDir(const std::string& prefix);

/// Writes `text` to `path`.
void writeFile(const std::string& path, const std::string& text);

}  // namespace colloco::test
