// URDF: the load path of `colloco model` (the pre-check, urdfdom, the model builder) and what
// the command prints, with the default options and with a floating base and balanced inertias.
// Documented errors: ModelError naming the file.
#include <sstream>

#include "colloco/model/model.hpp"
#include "commands.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  const std::string xml = fuzz::text(data, size);
  const std::string file = "fuzz-input.urdf";
  for (const bool floating : {false, true}) {
    bool loaded = false;
    fuzz::expectCleanResult<ModelError>(file, [&] {
      UrdfOptions options;
      options.floatingBase = floating;
      options.balanceInertia = floating;
      const Model model = loadUrdfString(xml, options, file);
      std::ostringstream out;
      cli::printModel(model, out);
      out << cli::modelJson(model).dump(2);
      loaded = true;
    });
    if (!loaded) break;  // the second load fails the same way
  }
  return 0;
}
