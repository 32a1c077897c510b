// Subcommands of the `colloco` program. Each returns the process exit code:
// 0 success, 1 validation failed, 2 bad input, 3 solver or numerical failure, 4 an output file
// could not be written.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "colloco/util/file_io.hpp"

namespace colloco::cli {

/// A problem with the user's input (file, key, value): exit code 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A result that is not finite, or a numerical failure at the user's input: exit code 3.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Exit codes.
enum ExitCode {
  kOk = 0,
  kValidationFailed = 1,
  kBadInput = 2,
  kSolverFailure = 3,  ///< also a non-finite result (NumericalError)
  kOutputFailure = 4   ///< an output file or folder could not be written (OutputError)
};

/// Runs a command's body and returns its exit code. Errors that already name their file
/// (InputError, InputFileError, ModelError, OutputError, NumericalError) pass unchanged; any
/// other exception (nlohmann-json, yaml-cpp, std::filesystem, MuJoCo, an invalid_argument from
/// a library) becomes InputError "CONTEXT: message", CONTEXT naming the command's input files.
int withContext(const std::string& context, const std::function<int()>& body);

void addModelCommands(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addOptimizeCommand(CLI::App& app, int& exitCode);
void addReplayCommand(CLI::App& app, int& exitCode);
void addRunCommand(CLI::App& app, int& exitCode);
void addValidateCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);
void addRobustnessCommand(CLI::App& app, int& exitCode);

/// Reads a whole file; InputError naming the path and the reason if it cannot.
std::string readFile(const std::string& path);

/// Reads and parses a JSON file; InputError naming the path if it cannot be read or parsed.
nlohmann::json readJsonFile(const std::string& path);

/// The scenario file a solution document names ("scenario.file", stored relative to the
/// solution's folder), resolved; InputError when it names none.
std::string scenarioOfSolution(const nlohmann::json& solution, const std::string& solutionFile);

}  // namespace colloco::cli
