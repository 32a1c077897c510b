// The `colloco` command-line program.
#include <iostream>

#include "colloco/model/model.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "commands.hpp"

int main(int argc, char** argv) {
  using namespace colloco::cli;
  CLI::App app{"colloco: optimal motions with a native multibody engine, validated in MuJoCo"};
  app.require_subcommand(1);
  int exitCode = kOk;
  // every command may solve NLPs or replay in MuJoCo: keep freed memory for reuse (see
  // ipopt_solver.hpp); the benchmarks then measure what the commands run
  colloco::keepFreedMemoryForReuse();
  // an interrupted run leaves no temporary files (file_io.hpp)
  colloco::installRemovalOnSignal();
  addModelCommands(app, exitCode);
  addBenchCommand(app, exitCode);
  addOptimizeCommand(app, exitCode);
  addReplayCommand(app, exitCode);
  addRunCommand(app, exitCode);
  addValidateCommand(app, exitCode);
  addRenderCommand(app, exitCode);
  addRobustnessCommand(app, exitCode);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kBadInput;
  } catch (const InputError& e) {
    std::cerr << "colloco: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const colloco::ModelError& e) {
    std::cerr << "colloco: error: " << e.what() << "\n";
    return kBadInput;
  } catch (const NumericalError& e) {
    std::cerr << "colloco: error: " << e.what() << "\n";
    return kSolverFailure;
  } catch (const colloco::OutputError& e) {
    std::cerr << "colloco: error: " << e.what() << "\n";
    return kOutputFailure;
  } catch (const std::exception& e) {
    std::cerr << "colloco: error: " << e.what() << "\n";
    return kBadInput;
  }
  return exitCode;
}
