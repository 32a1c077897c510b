// Solution JSON (solution.json of colloco optimize or run): the document as `colloco replay`
// and `colloco robustness` read it, its model loaded from the files it names, and every check
// the replay makes before it simulates (joint names, trajectory, layouts, the replay settings,
// the reference at the plan's ends); then the solve report and scenario file as `colloco
// render` reads them. Documented errors: mj::SolutionError, InputFileError and cli::InputError
// naming the solution file (or an existing file it names).
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/util/yaml_reader.hpp"
#include "commands.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  // relative paths in the document are resolved against this file's folder
  const std::string file = fuzz::scenarioDir() + "/fuzz-solution.json";
  const std::string text = fuzz::text(data, size);
  fuzz::expectCleanResult<mj::SolutionError, InputFileError>(file, [&] {
    const mj::SolutionDocument sol = mj::parseSolutionDocument(text, file);
    mj::SolutionReplayInput input = mj::inputFromSolution(sol);
    try {
      mj::checkReplayInput(input);
      const mj::ReplaySetup setup = mj::replaySetup(input, {});
      VecX q, v, u;
      const mj::Reference reference =
          mj::trajectoryReference(input.model, input.trajectory, input.muscles);
      reference(input.trajectory.startTime(), q, v, u);
      reference(input.trajectory.endTime(), q, v, u);
    } catch (const mj::SolutionError& e) {
      // `colloco replay` puts the solution file in front of the replay's errors
      throw mj::SolutionError(file + ": " + e.what());
    }
  });
  fuzz::expectCleanResult<cli::InputError>(file, [&] {
    nlohmann::json doc;
    try {
      doc = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception&) {
      return;  // readJsonFile's error (tested above through parseSolutionDocument)
    }
    cli::reportFromSolution(doc, file);
    cli::scenarioOfSolution(doc, file);
  });
  return 0;
}
