// Copies of shipped scenario files for tests that change a few keys and run them from elsewhere.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace colloco::test {

/// The whole text of a file.
inline std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `text` with the first `from` replaced by `to`; throws when `from` is not in it (the test's
/// set-up no longer matches the file it edits).
inline std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const size_t at = text.find(from);
  if (at == std::string::npos) throw std::runtime_error("test set-up: '" + from + "' not found");
  return text.replace(at, from.size(), to);
}

/// The scenario as a YAML tree whose model files (urdf, actuators, muscles) are absolute, so that
/// a changed copy may be written anywhere.
inline YAML::Node portableScenario(const std::string& file) {
  YAML::Node doc = YAML::LoadFile(file);
  const std::filesystem::path dir = std::filesystem::path(file).parent_path();
  for (const char* key : {"urdf", "actuators", "muscles"}) {
    if (doc["model"][key] && doc["model"][key].IsScalar())
      doc["model"][key] =
          std::filesystem::absolute(dir / doc["model"][key].as<std::string>()).string();
  }
  return doc;
}

/// Writes a YAML tree to `path`.
inline void writeYaml(const std::string& path, const YAML::Node& doc) {
  YAML::Emitter out;
  out << doc;
  std::ofstream(path) << out.c_str();
}

}  // namespace colloco::test
