// Guess trajectory (a scenario's guess.trajectory: a solution document or its "trajectory"),
// matched by name to the kick's and the trot's problems and sampled onto their grids as the
// solver's starting point. Documented errors: InputFileError naming the guess file.
#include <memory>
#include <vector>

#include "colloco/collocation/transcription.hpp"
#include "colloco/scenario/builder.hpp"
#include "fuzz_support.hpp"

namespace {

struct Target {
  colloco::scenario::Scenario scenario;
  colloco::scenario::BuiltProblem built;
  std::unique_ptr<colloco::Transcription> nlp;
};

std::unique_ptr<Target> target(const std::string& name, const std::string& guessFile) {
  using namespace colloco;
  auto t = std::make_unique<Target>();
  t->scenario = scenario::loadScenario(fuzz::sourceDir() + "/scenarios/" + name);
  t->scenario.guess.trajectory = guessFile;
  t->built = scenario::buildProblem(t->scenario);
  t->nlp = std::make_unique<Transcription>(t->built.problem, t->built.collocation.scheme,
                                           t->built.collocation.grids);
  return t;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  const std::string file = "fuzz-guess.json";
  static const std::vector<std::unique_ptr<Target>> targets = [&] {
    std::vector<std::unique_ptr<Target>> v;
    v.push_back(target("kick.yaml", file));
    v.push_back(target("trot.yaml", file));
    return v;
  }();
  const std::string text = fuzz::text(data, size);
  for (const auto& t : targets) {
    fuzz::expectCleanResult<InputFileError>(file, [&] {
      const Trajectory guess = scenario::parseGuess(text, t->scenario, t->built.problem);
      t->nlp->setGuess(guess);
      std::vector<double> x(t->nlp->numVariables());
      t->nlp->initialPoint(x.data());
      t->nlp->setGuessFromProblem();
    });
  }
  return 0;
}
