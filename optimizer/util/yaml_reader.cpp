#include "colloco/util/yaml_reader.hpp"

#include <cmath>
#include <fstream>
#include <sstream>

namespace colloco {

YamlNode::YamlNode(YAML::Node node, std::string file, std::string path)
    : node_(std::move(node)), file_(std::move(file)), path_(std::move(path)) {}

YamlNode YamlNode::parse(const std::string& text, const std::string& file) {
  try {
    YAML::Node root = YAML::Load(text);
    if (!root.IsDefined() || root.IsNull()) {
      throw InputFileError(file + ": the file is empty");
    }
    return YamlNode(root, file, "");
  } catch (const YAML::ParserException& e) {
    throw InputFileError(file + ":" + std::to_string(e.mark.line + 1) +
                         ": not valid YAML: " + e.msg);
  }
}

YamlNode YamlNode::load(const std::string& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputFileError(file + ": cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), file);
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
