// Subcommands of the `colloco` program. Each returns the process exit code:
// 0 success, 1 validation failed, 2 bad input, 3 solver failure.
#pragma once

#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace colloco::cli {

/// A problem with the user's input (file, key, value): exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes.
enum ExitCode { kOk = 0, kValidationFailed = 1, kBadInput = 2, kSolverFailure = 3 };

void addModelCommands(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addOptimizeCommand(CLI::App& app, int& exitCode);
void addReplayCommand(CLI::App& app, int& exitCode);
void addRunCommand(CLI::App& app, int& exitCode);
void addValidateCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);

/// Reads a whole file; InputError naming the path if it cannot.
std::string readFile(const std::string& path);

}  // namespace colloco::cli
