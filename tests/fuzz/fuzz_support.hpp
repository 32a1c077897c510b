// Shared pieces of the fuzz targets: the input as text, where the shipped files are, and the
// oracle. A reader passes when it returns, or throws one of the error types it documents with a
// message that names the file (the input's name, or an existing file the input refers to). Any
// other outcome is a finding: the target prints it and aborts, and libFuzzer (or the regression
// driver) reports the input. Crashes, leaks and UBSan reports are findings by themselves.
#pragma once

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <typeinfo>

namespace colloco::fuzz {

/// The source tree (models/, scenarios/, tests/data/).
std::string sourceDir();

/// A folder of this build in which "../models", "../../models" and "../../../models" all name
/// the source tree's models/ (and "../bad_urdf" tests/data/bad_urdf), so that the shipped
/// scenario files, which live at those depths, find their files from one place.
std::string scenarioDir();

inline std::string text(const uint8_t* data, size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Prints "fuzz finding: WHAT" and aborts.
[[noreturn]] void finding(const std::string& what);

/// True when `message` names `file`, or starts with "PATH:" for an existing file PATH.
bool namesFile(const std::string& message, const std::string& file);

/// Checks an exception thrown by a reader: `accepted` says whether its type is a documented
/// error; its message must name `file`. Otherwise a finding.
void checkError(const std::exception& e, bool accepted, const std::string& file);

/// Counts of the outcomes so far (the regression driver prints them): readers that returned,
/// and documented errors.
struct Outcomes {
  long read = 0, errors = 0;
};
Outcomes& outcomes();

/// With the environment variable COLLOCO_FUZZ_VERBOSE set, prints each outcome to stderr.
void report(const std::string& file, const std::string& error);

/// Runs `body` (the reader); the documented error types are Accepted...
template <class... Accepted>
void expectCleanResult(const std::string& file, const std::function<void()>& body) {
  try {
    body();
    ++outcomes().read;
    report(file, "");
  } catch (const std::exception& e) {
    checkError(e, (... || (dynamic_cast<const Accepted*>(&e) != nullptr)), file);
    ++outcomes().errors;
    report(file, e.what());
  } catch (...) {
    finding("an exception that is not a std::exception escaped the reader of " + file);
  }
}

}  // namespace colloco::fuzz

// libFuzzer's entry points, defined by each target.
extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);
