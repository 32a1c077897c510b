// main() of the fuzz targets without libFuzzer: runs LLVMFuzzerTestOneInput once on every file
// given, and on every file in every folder given (not recursive). An argument "@LIST" reads
// more arguments from the file LIST, one a line. "--expect-read=N" fails the run (exit 1) when
// fewer than N reader calls returned: the valid inputs among the files must read, which shows
// that the target reaches the reader (paths resolve, models load). A finding aborts the program
// (see fuzz_support.hpp); a clean run prints how many inputs it ran, how many reader calls returned
// and how many gave a clean error, and exits 0.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerInitialize(int* argc, char*** argv) __attribute__((weak));

namespace {

namespace fs = std::filesystem;

void collect(const std::string& arg, std::vector<std::string>& files) {
  if (!arg.empty() && arg[0] == '@') {
    std::ifstream list(arg.substr(1));
    if (!list) {
      std::fprintf(stderr, "cannot read the list %s\n", arg.c_str() + 1);
      std::exit(2);
    }
    for (std::string line; std::getline(list, line);)
      if (!line.empty()) collect(line, files);
    return;
  }
  std::error_code ec;
  if (fs::is_directory(arg, ec)) {
    std::vector<std::string> inDir;
    for (const auto& e : fs::directory_iterator(arg))
      if (e.is_regular_file()) inDir.push_back(e.path().string());
    std::sort(inDir.begin(), inDir.end());
    files.insert(files.end(), inDir.begin(), inDir.end());
  } else if (fs::is_regular_file(arg, ec)) {
    files.push_back(arg);
  } else {
    std::fprintf(stderr, "no such file or folder: %s\n", arg.c_str());
    std::exit(2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (LLVMFuzzerInitialize) LLVMFuzzerInitialize(&argc, &argv);
  std::vector<std::string> files;
  long expectRead = 0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("--expect-read=", 0) == 0)
      expectRead = std::atol(arg.c_str() + 14);
    else
      collect(arg, files);
  }
  for (const std::string& f : files) {
    std::ifstream in(f, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::fprintf(stderr, "running %s\n", f.c_str());
    LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  }
  const colloco::fuzz::Outcomes& o = colloco::fuzz::outcomes();
  std::printf("%zu inputs ran without a finding (readers: %ld returned, %ld clean errors)\n",
              files.size(), o.read, o.errors);
  if (o.read < expectRead) {
    std::printf("expected at least %ld reader calls to return\n", expectRead);
    return 1;
  }
  return 0;
}
