// Strict reading of YAML input files: every error names the file, the line and the key, and
// says what was expected. Unknown keys are errors.
#pragma once

#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <stdexcept>
#include <string>
#include <vector>

namespace colloco {

/// A bad input file; the message is "FILE:LINE: key 'a.b': what was expected".
class InputFileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A YAML node with the file and key path it came from.
class YamlNode {
 public:
  YamlNode(YAML::Node node, std::string file, std::string path);
  /// Parses a file (InputFileError if it cannot be read or is not YAML).
  static YamlNode load(const std::string& file);
  /// Parses a document given as text; `file` is used in messages.
  static YamlNode parse(const std::string& text, const std::string& file);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const { return node_.Mark().line + 1; }
  const YAML::Node& raw() const { return node_; }

  bool isMap() const { return node_.IsMap(); }
  bool isSequence() const { return node_.IsSequence(); }
  bool isScalar() const { return node_.IsScalar(); }

  /// Requires a map whose keys are all in `allowed`.
  void expectKeys(std::initializer_list<const char*> allowed) const;
  bool has(const std::string& key) const;
  /// Required child (InputFileError naming the missing key).
  YamlNode at(const std::string& key) const;
  /// Elements of a sequence (InputFileError if not a sequence).
  std::vector<YamlNode> elements() const;
  /// Keys of a map, in file order.
  std::vector<std::string> keys() const;

  double asNumber() const;
  int asInt() const;
  bool asBool() const;
  std::string asString() const;
  std::vector<double> asNumbers() const;

  double number(const std::string& key) const { return at(key).asNumber(); }
  double number(const std::string& key, double fallback) const;
  int integer(const std::string& key, int fallback) const;
  bool boolean(const std::string& key, bool fallback) const;
  std::string string(const std::string& key) const { return at(key).asString(); }
  std::string string(const std::string& key, const std::string& fallback) const;

  /// Throws InputFileError "FILE:LINE: key 'PATH': message".
  [[noreturn]] void fail(const std::string& message) const;

 private:
  YAML::Node node_;
  std::string file_;
  std::string path_;
};

}  // namespace colloco
