#include "colloco/util/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <map>

#include "colloco/util/file_io.hpp"

namespace colloco {

YamlNode::YamlNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

namespace {

// Deepest nesting of flow collections ([...], {...}) a file may have: yaml-cpp parses them
// recursively, so a deeper one would overflow the stack. Scenario and muscle files need a few.
constexpr int kMaxFlowNesting = 64;
// Nodes a document may expand to (aliases count once per use), against alias bombs.
constexpr size_t kMaxNodes = 2000000;

// Line where flow nesting first exceeds kMaxFlowNesting, or 0. Quoted scalars and comments are
// skipped; anything else that looks like a bracket counts (an overestimate is harmless here).
int tooDeepFlow(const std::string& s) {
  int depth = 0, line = 1;
  char quote = 0;
  bool comment = false;
  for (size_t i = 0; i < s.size(); ++i) {
    const char c = s[i];
    if (c == '\n') {
      ++line;
      comment = false;
      continue;
    }
    if (comment) continue;
    if (quote) {
      if (c == quote) quote = 0;
      continue;
    }
    if ((c == '"' || c == '\'') && (i == 0 || std::strchr(" \t[{,:", s[i - 1]))) {
      quote = c;
    } else if (c == '#' && (i == 0 || s[i - 1] == ' ' || s[i - 1] == '\t')) {
      comment = true;
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxFlowNesting) return line;
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
  return 0;
}

// Every map of the document: scalar keys, each key once (yaml-cpp keeps the first of two
// equal keys without a word). Iterative, so the depth of the document does not matter.
void checkMaps(const YAML::Node& root, const std::string& file) {
  std::vector<YAML::Node> stack{root};
  size_t visited = 0;
  while (!stack.empty()) {
    const YAML::Node node = stack.back();
    stack.pop_back();
    if (++visited > kMaxNodes)
      throw InputFileError(file + ": the document expands to more than " +
                           std::to_string(kMaxNodes) + " nodes (aliases)");
    if (node.IsSequence()) {
      for (auto it = node.begin(); it != node.end(); ++it) stack.push_back(*it);
    } else if (node.IsMap()) {
      std::map<std::string, int> seen;
      for (auto it = node.begin(); it != node.end(); ++it) {
        const int line = it->first.Mark().line + 1;
        if (!it->first.IsScalar())
          throw InputFileError(file + ":" + std::to_string(line) +
                               ": a key must be a plain name, not a list or a map");
        const std::string& key = it->first.Scalar();
        const auto [first, inserted] = seen.emplace(key, line);
        if (!inserted)
          throw InputFileError(file + ":" + std::to_string(line) + ": key '" + key +
                               "' appears twice in the same map (first on line " +
                               std::to_string(first->second) + ")");
        stack.push_back(it->second);
      }
    }
  }
}

}  // namespace

YamlNode YamlNode::parse(const std::string& text, const std::string& file) {
  const size_t bad = firstInvalidUtf8(text);
  if (bad != std::string::npos)
    throw InputFileError(file + ":" + std::to_string(lineAt(text, bad)) +
                         ": not valid UTF-8 (byte offset " + std::to_string(bad) + ")");
  if (const int line = tooDeepFlow(text))
    throw InputFileError(file + ":" + std::to_string(line) + ": lists or maps nested more than " +
                         std::to_string(kMaxFlowNesting) + " deep");
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw InputFileError(file + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: " + e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) throw InputFileError(file + ": the file is empty");
  try {
    checkMaps(root, file);
  } catch (const YAML::Exception& e) {
    throw InputFileError(file + ":" + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  return YamlNode(root, file, "");
}

YamlNode YamlNode::load(const std::string& file) {
  std::string text;
  const std::string error = readWholeFile(file, text);
  if (!error.empty()) throw InputFileError(file + ": cannot read the file: " + error);
  return parse(text, file);
}

void YamlNode::fail(const std::string& message) const {
  std::string where = file_ + ":" + std::to_string(line());
  if (!path_.empty()) where += ": key '" + path_ + "'";
  throw InputFileError(where + ": " + message);
}

void YamlNode::expectKeys(std::initializer_list<const char*> allowed) const {
  if (!node_.IsMap()) fail("expected a map of keys");
  for (auto it = node_.begin(); it != node_.end(); ++it) {
    const std::string key = it->first.as<std::string>();
    bool ok = false;
    for (const char* a : allowed) ok |= key == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      YamlNode(it->first, file_, path_.empty() ? key : path_ + "." + key)
          .fail("unknown key (expected one of: " + list + ")");
    }
  }
}

bool YamlNode::has(const std::string& key) const {
  return node_.IsMap() && node_[key].IsDefined() && !node_[key].IsNull();
}

YamlNode YamlNode::at(const std::string& key) const {
  if (!node_.IsMap()) fail("expected a map containing '" + key + "'");
  const YAML::Node child = node_[key];
  const std::string childPath = path_.empty() ? key : path_ + "." + key;
  if (!child.IsDefined() || child.IsNull()) fail("missing required key '" + childPath + "'");
  return YamlNode(child, file_, childPath);
}

std::vector<YamlNode> YamlNode::elements() const {
  if (!node_.IsSequence()) fail("expected a list");
  std::vector<YamlNode> out;
  for (size_t i = 0; i < node_.size(); ++i) {
    out.emplace_back(node_[i], file_, path_ + "[" + std::to_string(i) + "]");
  }
  return out;
}

std::vector<std::string> YamlNode::keys() const {
  if (!node_.IsMap()) fail("expected a map");
  std::vector<std::string> out;
  for (auto it = node_.begin(); it != node_.end(); ++it) out.push_back(it->first.as<std::string>());
  return out;
}

double YamlNode::asNumber() const {
  if (!node_.IsScalar()) fail("expected a number");
  const std::string text = node_.Scalar();
  double value;
  try {
    value = node_.as<double>();
  } catch (const YAML::Exception&) {
    fail("expected a number, got '" + text + "'");
  }
  if (!std::isfinite(value)) fail("expected a finite number, got '" + text + "'");
  return value;
}

int YamlNode::asInt() const {
  if (!node_.IsScalar()) fail("expected an integer");
  try {
    return node_.as<int>();
  } catch (const YAML::Exception&) {
    fail("expected an integer, got '" + node_.Scalar() + "'");
  }
}

bool YamlNode::asBool() const {
  if (!node_.IsScalar()) fail("expected true or false");
  try {
    return node_.as<bool>();
  } catch (const YAML::Exception&) {
    fail("expected true or false, got '" + node_.Scalar() + "'");
  }
}

std::string YamlNode::asString() const {
  if (!node_.IsScalar()) fail("expected a string");
  return node_.Scalar();
}

std::vector<double> YamlNode::asNumbers() const {
  std::vector<double> out;
  for (const auto& e : elements()) out.push_back(e.asNumber());
  return out;
}

double YamlNode::number(const std::string& key, double fallback) const {
  return has(key) ? at(key).asNumber() : fallback;
}
int YamlNode::integer(const std::string& key, int fallback) const {
  return has(key) ? at(key).asInt() : fallback;
}
bool YamlNode::boolean(const std::string& key, bool fallback) const {
  return has(key) ? at(key).asBool() : fallback;
}
std::string YamlNode::string(const std::string& key, const std::string& fallback) const {
  return has(key) ? at(key).asString() : fallback;
}

}  // namespace colloco
