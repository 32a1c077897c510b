// Muscle file (YAML) for the kick leg, then the muscle torques and their derivatives at the
// model's neutral state with half activation, as the kick's dynamics first evaluate them.
// Documented errors: InputFileError naming the file.
#include "colloco/muscle/muscle.hpp"
#include "colloco/util/yaml_reader.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  static const Model leg = loadUrdf(fuzz::sourceDir() + "/models/kick_leg/leg.urdf");
  const std::string file = "fuzz-muscles.yaml";
  fuzz::expectCleanResult<InputFileError>(file, [&] {
    const MuscleModel mm = parseMuscles(fuzz::text(data, size), file, leg);
    MuscleData md(mm);
    const VecX q = VecX::Zero(leg.nv), v = VecX::Zero(leg.nv);
    const VecX gamma = VecX::Constant(mm.size(), 0.5);
    muscleTorques(mm, md, q, v, gamma, true);
  });
  return 0;
}
