// State JSON: `colloco dynamics --mass-matrix --derivatives` at the state, for a fixed-base
// model (the kick leg) and a floating-base one (the quadruped). Documented errors: InputError
// (bad state) and NumericalError (a result that is not finite), naming the state file.
#include "colloco/model/model.hpp"
#include "commands.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  static const Model leg = loadUrdf(fuzz::sourceDir() + "/models/kick_leg/leg.urdf");
  static const Model quadruped =
      loadUrdf(fuzz::sourceDir() + "/models/quadruped/quadruped.urdf", {true});
  const std::string file = "fuzz-state.json";
  const std::string text = fuzz::text(data, size);
  for (const Model* model : {&leg, &quadruped}) {
    fuzz::expectCleanResult<cli::InputError, cli::NumericalError>(file, [&] {
      cli::requireUtf8(text, file);
      cli::dynamicsJson(*model, file, text, true, true).dump();
    });
  }
  return 0;
}
