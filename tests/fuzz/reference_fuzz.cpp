// Tracking reference, read as CSV and as JSON (the two formats a scenario's tracking.reference
// may have). Documented errors: InputFileError naming the file.
#include "colloco/scenario/scenario.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace colloco;
  const std::string text = fuzz::text(data, size);
  for (const std::string file : {"fuzz-reference.csv", "fuzz-reference.json"}) {
    fuzz::expectCleanResult<InputFileError>(file, [&] {
      std::vector<double> time;
      std::map<std::string, std::vector<double>> positions;
      scenario::parseReference(text, file, time, positions);
    });
  }
  return 0;
}
