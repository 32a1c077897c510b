// Subcommands of the `colloco` program. Each returns the process exit code:
// 0 success, 1 validation failed, 2 bad input, 3 solver or numerical failure, 4 an output file
// could not be written.
#pragma once

#include <CLI/CLI.hpp>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "colloco/model/model.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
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
/// (InputError, InputFileError, ModelError, OutputError, NumericalError) pass unchanged; a
/// SingularContactError becomes NumericalError "CONTEXT: message"; any
/// other exception (nlohmann-json, yaml-cpp, std::filesystem, MuJoCo, an invalid_argument from
/// a library) becomes InputError "CONTEXT: message", CONTEXT naming the command's input files.
int withContext(const std::string& context, const std::function<int()>& body);

/// A new run id, "YYYYMMDDTHHMMSSZ-xxxxxxxx" (UTC time and 32 random bits). Each command that
/// writes outputs stamps them with one, so that a file an earlier run left in the same folder
/// can be told apart from this run's.
std::string newRunId();

/// The FNV-1a 64-bit hash of `content` as 16 hex digits: a fingerprint of a file's content.
std::string contentHash(const std::string& content);

/// The files one command wrote into a folder, as report.json's "outputs": each path relative
/// to the folder → {"bytes", "fnv1a64"}. A file in the folder that is not listed, or whose
/// size or hash differs, is not this run's.
class RunOutputs {
 public:
  explicit RunOutputs(std::string dir) : dir_(std::move(dir)) {}
  /// Records a file by the content that was written to it.
  void add(const std::string& relativePath, const std::string& content);
  /// Records a file by reading it back; OutputError if it cannot be read.
  void addFile(const std::string& relativePath);
  /// Records a figure: `pngPath` (".png") and the SVG beside it, when one was written.
  void addFigure(const std::string& pngPath);
  const nlohmann::json& json() const { return files_; }

 private:
  std::string dir_;
  nlohmann::json files_ = nlohmann::json::object();
};

void addModelCommands(CLI::App& app, int& exitCode);
void addBenchCommand(CLI::App& app, int& exitCode);
void addOptimizeCommand(CLI::App& app, int& exitCode);
void addReplayCommand(CLI::App& app, int& exitCode);
void addRunCommand(CLI::App& app, int& exitCode);
void addValidateCommand(CLI::App& app, int& exitCode);
void addRenderCommand(CLI::App& app, int& exitCode);
void addRobustnessCommand(CLI::App& app, int& exitCode);

/// Reads a whole file; InputError naming the path and the reason if it cannot, or if the text
/// is not valid UTF-8 (requireUtf8).
std::string readFile(const std::string& path);
/// InputError "PATH:LINE: not valid UTF-8 (byte offset N)" for text that is not UTF-8.
void requireUtf8(const std::string& text, const std::string& path);

/// Reads and parses a JSON file; InputError naming the path if it cannot be read or parsed.
nlohmann::json readJsonFile(const std::string& path);

/// The text `colloco model` prints for a model, and its JSON form (`--json`).
void printModel(const Model& model, std::ostream& out);
nlohmann::json modelJson(const Model& model);

/// What `colloco dynamics` prints: forward dynamics of `model` at the state `stateText` (the text
/// of `stateFile`: a JSON object with any of "q", "v", "tau", each joint name → number; absent
/// ones are zero), with the mass matrix and bias forces (`massMatrix`) and dqdd_dq, dqdd_dv,
/// dqdd_dtau (`derivatives`). InputError naming the state file (and key) for a bad state;
/// NumericalError naming the model, the joint and the state file for a result that is not finite.
nlohmann::json dynamicsJson(const Model& model, const std::string& stateFile,
                            const std::string& stateText, bool massMatrix, bool derivatives);

/// The solve report as recorded in a solution document ("solve" and "nlp"), for `colloco
/// render`; InputError naming `file` when a field is missing or of the wrong type.
SolveReport reportFromSolution(const nlohmann::json& solution, const std::string& file);

/// The scenario file a solution document names ("scenario.file", stored relative to the
/// solution's folder), resolved; InputError when it names none.
std::string scenarioOfSolution(const nlohmann::json& solution, const std::string& solutionFile);

}  // namespace colloco::cli
