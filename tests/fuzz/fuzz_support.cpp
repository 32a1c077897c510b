#include "fuzz_support.hpp"

#include <cxxabi.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

namespace colloco::fuzz {

namespace fs = std::filesystem;

std::string sourceDir() {
  return COLLOCO_SOURCE_DIR;
}

std::string scenarioDir() {
  // made at configure time (tests/fuzz/CMakeLists.txt): T/models, T/a/models, T/a/b/models,
  // T/a/b/bad_urdf are links into the source tree, T/a/b/c is the folder returned
  return COLLOCO_FUZZ_SCENARIO_DIR;
}

Outcomes& outcomes() {
  static Outcomes o;
  return o;
}

void report(const std::string& file, const std::string& error) {
  static const bool verbose = std::getenv("COLLOCO_FUZZ_VERBOSE") != nullptr;
  if (!verbose) return;
  if (error.empty())
    std::fprintf(stderr, "  %s: read\n", file.c_str());
  else
    std::fprintf(stderr, "  %s: error: %s\n", file.c_str(), error.c_str());
}

void finding(const std::string& what) {
  std::fprintf(stderr, "fuzz finding: %s\n", what.c_str());
  std::fflush(stderr);
  std::abort();
}

bool namesFile(const std::string& message, const std::string& file) {
  if (message.find(file) != std::string::npos) return true;
  const size_t colon = message.find(':');
  if (colon == std::string::npos || colon == 0) return false;
  std::error_code ec;
  return fs::is_regular_file(message.substr(0, colon), ec);
}

void checkError(const std::exception& e, bool accepted, const std::string& file) {
  const std::string what = e.what();
  if (!accepted) {
    int status = 0;
    const std::unique_ptr<char, decltype(&std::free)> name(
        abi::__cxa_demangle(typeid(e).name(), nullptr, nullptr, &status), &std::free);
    finding("an exception of type " + std::string(status == 0 ? name.get() : typeid(e).name()) +
            " that the reader does not document escaped it: " + what);
  }
  if (!namesFile(what, file)) finding("an error that does not name " + file + ": " + what);
}

}  // namespace colloco::fuzz
