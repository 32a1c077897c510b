#include "run_command.hpp"

#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace colloco::test {

namespace {
std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

std::string makeTempDir(const std::string& prefix) {
  std::string templ = (std::filesystem::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(templ.data())) throw std::runtime_error("mkdtemp failed");
  return templ;
}

void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error("cannot write " + path);
}

CommandResult runCommand(const std::string& command) {
  const std::string dir = makeTempDir("colloco-cmd");
  const std::string outPath = dir + "/out", errPath = dir + "/err";
  const std::string full = "( " + command + " ) </dev/null >" + outPath + " 2>" + errPath;
  const int status = std::system(full.c_str());
  CommandResult r;
  if (WIFEXITED(status)) {
    r.exitCode = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exitCode = 128 + WTERMSIG(status);
  }
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  std::filesystem::remove_all(dir);
  return r;
}

std::string collocoBinary() {
  return COLLOCO_BINARY;
}

}  // namespace colloco::test
