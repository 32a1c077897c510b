// Drive file (a scenario's model.actuators, YAML) for the humanoid and the quadruped, applied
// to the models, then the torque-speed bounds of every joint at rest and at speed.
// Documented errors: InputFileError and ModelError naming the file.
#include "colloco/model/actuators.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  static const Model humanoid =
      loadUrdf(fuzz::sourceDir() + "/models/humanoid/humanoid.urdf", {true});
  static const Model quadruped =
      loadUrdf(fuzz::sourceDir() + "/models/quadruped/quadruped.urdf", {true});
  const std::string file = "fuzz-actuators.yaml";
  const std::string text = fuzz::text(data, size);
  for (const Model* base : {&humanoid, &quadruped}) {
    fuzz::expectCleanResult<InputFileError, ModelError>(file, [&] {
      const YamlNode root = YamlNode::parse(text, file);
      const ActuatorMap drives = readActuators(root, *base, fuzz::sourceDir() + "/models");
      Model model = *base;
      applyActuators(model, drives);
      for (int i = 0; i < model.nv; ++i)
        for (const double speed : {0.0, 1.0, -1e3}) {
          double lo = 0.0, hi = 0.0;
          torqueSpeedBounds(model, i, speed, lo, hi);
        }
      actuatorsFromValues(actuatorValues(drives));
    });
  }
  return 0;
}
