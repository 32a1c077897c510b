// Scenario YAML: what `colloco optimize` and `colloco run` do with a scenario file before the
// solver's first iteration. The file is parsed and checked (with its model, muscle, drive and
// reference files), its render and robustness maps read, its problem built and transcribed,
// the starting point evaluated once (objective, constraints, Jacobian); then the starting point,
// as a plan, goes through the replay settings and the validation map as the run's later stages
// read them. Relative paths resolve as they do for the shipped scenario files (scenarioDir()).
// Documented errors: InputFileError naming the scenario (or an existing file it names).
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/run/run.hpp"
#include "colloco/scenario/builder.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  const std::string dir = fuzz::scenarioDir();
  const std::string file = dir + "/fuzz-scenario.yaml";
  const std::string text = fuzz::text(data, size);
  fuzz::expectCleanResult<InputFileError>(file, [&] {
    const scenario::Scenario sc = scenario::parseScenario(text, file, dir);
    const run::RunScenario later = run::runScenarioOf(sc);
    scenario::BuiltProblem built = scenario::buildProblem(sc);
    Transcription nlp(built.problem, built.collocation.scheme, built.collocation.grids,
                      built.collocation.hessian);
    if (built.guess) nlp.setGuess(*built.guess);
    std::vector<double> x(nlp.numVariables()), g(nlp.numConstraints()), jac(nlp.jacobianNonZeros()),
        grad(nlp.numVariables());
    nlp.initialPoint(x.data());
    double f = 0.0;
    nlp.objective(x.data(), true, f);
    nlp.gradient(x.data(), false, grad.data());
    nlp.constraints(x.data(), false, g.data());
    nlp.jacobianValues(x.data(), false, jac.data());

    mj::SolutionReplayInput input;
    input.name = sc.name;
    input.model = sc.model;
    input.muscles = sc.muscleModel;
    input.trajectory = scenario::completeCycle(sc, nlp.trajectory(x.data()));
    input.replay = later.replay;
    input.configFile = later.file;
    input.actuators = sc.actuators;
    input.urdfOptions.floatingBase = sc.floatingBase;
    input.urdfOptions.lockedJoints = sc.lockedJoints;
    input.urdfOptions.balanceInertia = sc.balanceInertia;
    mj::checkReplayInput(input);
    mj::replaySetup(input, {});
    run::validateScenarioReplay(nlohmann::json::object(), later.validation, later.file);
  });
  return 0;
}
