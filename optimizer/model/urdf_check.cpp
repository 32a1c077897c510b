#include "urdf_check.hpp"

#include <tinyxml.h>

#include <charconv>
#include <cmath>
#include <map>
#include <set>
#include <vector>

#include "colloco/model/model.hpp"
#include "colloco/util/file_io.hpp"

namespace colloco::detail {

namespace {

// An attribute value as it may appear in a message: at most 40 bytes, control bytes escaped.
std::string quoted(const std::string& text) {
  std::string out = "'";
  for (size_t i = 0; i < text.size() && i < 40; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c < 0x20 || c == 0x7f) {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (text.size() > 40) out += "...";
  return out + "'";
}

// Offset where element nesting first exceeds kMaxUrdfNesting, or npos. A conservative scan of
// the markup (comments, CDATA, processing instructions and declarations skipped, quoted
// attribute values honoured), so that TinyXML's recursive parser never sees a deep document.
size_t tooDeep(const std::string& s) {
  int depth = 0;
  size_t i = 0;
  const size_t n = s.size();
  auto skipPast = [&](const char* end) {
    const size_t at = s.find(end, i);
    i = at == std::string::npos ? n : at + std::char_traits<char>::length(end);
  };
  while (i < n) {
    if (s[i] != '<') {
      ++i;
      continue;
    }
    if (s.compare(i, 4, "<!--") == 0) {
      skipPast("-->");
    } else if (s.compare(i, 9, "<![CDATA[") == 0) {
      skipPast("]]>");
    } else if (s.compare(i, 2, "<?") == 0) {
      skipPast("?>");
    } else if (s.compare(i, 2, "<!") == 0) {
      skipPast(">");
    } else if (s.compare(i, 2, "</") == 0) {
      --depth;
      skipPast(">");
    } else {
      const size_t start = i;
      char quote = 0;
      ++i;
      while (i < n && (quote || s[i] != '>')) {
        if (quote) {
          if (s[i] == quote) quote = 0;
        } else if (s[i] == '"' || s[i] == '\'') {
          quote = s[i];
        }
        ++i;
      }
      const bool selfClosing = i < n && s[i - 1] == '/';
      ++i;
      if (!selfClosing && ++depth > kMaxUrdfNesting) return start;
    }
  }
  return std::string::npos;
}

struct Checker {
  const std::string& source;

  [[noreturn]] void fail(const TiXmlBase* at, const std::string& what) const {
    throw ModelError(source + ":" + std::to_string(at ? at->Row() : 1) + ": " + what);
  }

  // Parses `text` as urdfdom's strToDouble would accept it (classic locale, whole text, an
  // optional leading '+'), and requires a finite value of magnitude <= `bound`.
  double number(const TiXmlElement* e, const std::string& where, const char* attribute,
                const std::string& text, double bound) const {
    const std::string prefix = where + " <" + e->ValueStr() + "> " + attribute + ": ";
    const char* first = text.data();
    const char* last = text.data() + text.size();
    while (first < last && (*first == ' ' || *first == '\t' || *first == '\n' || *first == '\r'))
      ++first;
    if (first < last && *first == '+') ++first;
    double value = 0.0;
    const auto [end, ec] = std::from_chars(first, last, value);
    if (ec == std::errc::result_out_of_range)
      fail(e, prefix + quoted(text) + " does not fit a double (magnitude above 1.8e308)");
    if (ec != std::errc() || end != last || first == last)
      fail(e, prefix + quoted(text) + " is not a number");
    if (!std::isfinite(value)) fail(e, prefix + quoted(text) + " is not a finite number");
    if (std::abs(value) > bound) {
      fail(e, prefix + quoted(text) + " is beyond the largest magnitude accepted here (" +
                  (bound >= 1e300 ? std::string("any finite number") : std::string("1e9")) + ")");
    }
    return value;
  }

  // A required or optional scalar attribute.
  void scalar(const TiXmlElement* e, const std::string& where, const char* attribute, bool required,
              double bound = 1e9) const {
    const std::string* text = e->Attribute(std::string(attribute));
    if (!text) {
      if (required)
        fail(e, where + " <" + e->ValueStr() + ">: missing attribute '" + attribute + "'");
      return;
    }
    number(e, where, attribute, *text, bound);
  }

  // A vector attribute of `count` numbers separated by spaces (urdfdom splits on ' '); its
  // values (none when it is absent).
  std::vector<double> vector(const TiXmlElement* e, const std::string& where, const char* attribute,
                             int count, bool required) const {
    const std::string* text = e->Attribute(std::string(attribute));
    if (!text) {
      if (required)
        fail(e, where + " <" + e->ValueStr() + ">: missing attribute '" + attribute + "'");
      return {};
    }
    std::vector<double> values;
    int found = 0;
    size_t i = 0;
    while (i < text->size()) {
      if ((*text)[i] == ' ') {
        ++i;
        continue;
      }
      size_t j = text->find(' ', i);
      if (j == std::string::npos) j = text->size();
      values.push_back(number(e, where, attribute, text->substr(i, j - i), 1e9));
      ++found;
      i = j;
    }
    if (found != count) {
      fail(e, where + " <" + e->ValueStr() + "> " + attribute + ": " + quoted(*text) + " has " +
                  std::to_string(found) + " numbers, expected " + std::to_string(count));
    }
    return values;
  }

  void origin(const TiXmlElement* parent, const std::string& where) const {
    for (const TiXmlElement* o = parent->FirstChildElement("origin"); o;
         o = o->NextSiblingElement("origin")) {
      vector(o, where, "xyz", 3, false);
      vector(o, where, "rpy", 3, false);
    }
  }

  // The material's colours are checked; a named material with a <color> is recorded.
  void material(const TiXmlElement* m, const std::string& where, UrdfCounts& counts) const {
    for (const TiXmlElement* c = m->FirstChildElement("color"); c;
         c = c->NextSiblingElement("color")) {
      // urdfdom turns a component outside [0, 1] into black without saying so
      for (double v : vector(c, where, "rgba", 4, true)) {
        if (v < 0.0 || v > 1.0)
          fail(c, where + " <color> rgba: " + quoted(*c->Attribute(std::string("rgba"))) +
                      " has a component outside [0, 1]");
      }
      if (const char* name = m->Attribute("name")) counts.coloredMaterials.insert(name);
    }
  }

  void geometry(const TiXmlElement* owner, const std::string& where) const {
    const TiXmlElement* g = owner->FirstChildElement("geometry");
    if (!g) fail(owner, where + ": <" + owner->ValueStr() + "> has no <geometry>");
    const TiXmlElement* shape = g->FirstChildElement();
    if (!shape) fail(g, where + ": <geometry> is empty (expected box, cylinder, sphere or mesh)");
    const std::string& type = shape->ValueStr();
    if (type == "box") {
      vector(shape, where, "size", 3, true);
    } else if (type == "cylinder") {
      scalar(shape, where, "radius", true);
      scalar(shape, where, "length", true);
    } else if (type == "sphere") {
      scalar(shape, where, "radius", true);
    } else if (type == "mesh") {
      if (!shape->Attribute("filename"))
        fail(shape, where + " <mesh>: missing attribute 'filename'");
      vector(shape, where, "scale", 3, false);
    } else {
      fail(shape, where + ": unknown geometry <" + type + "> (expected box, cylinder, sphere or " +
                      "mesh)");
    }
  }

  void link(const TiXmlElement* l, const std::string& where, UrdfCounts& counts) const {
    for (const TiXmlElement* in = l->FirstChildElement("inertial"); in;
         in = in->NextSiblingElement("inertial")) {
      const std::string w = where + " <inertial>";
      origin(in, w);
      const TiXmlElement* mass = in->FirstChildElement("mass");
      if (!mass) fail(in, w + ": missing <mass>");
      scalar(mass, w, "value", true);
      const TiXmlElement* inertia = in->FirstChildElement("inertia");
      if (!inertia) fail(in, w + ": missing <inertia>");
      for (const char* a : {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}) scalar(inertia, w, a, true);
    }
    for (const char* kind : {"visual", "collision"}) {
      for (const TiXmlElement* v = l->FirstChildElement(kind); v; v = v->NextSiblingElement(kind)) {
        const std::string w = where + " <" + kind + ">";
        origin(v, w);
        geometry(v, w);
        for (const TiXmlElement* m = v->FirstChildElement("material"); m;
             m = m->NextSiblingElement("material")) {
          // urdfdom refuses the whole document for a visual's material without a name
          if (!m->Attribute("name")) fail(m, w + " <material>: missing attribute 'name'");
          material(m, w + " <material>", counts);
        }
      }
    }
  }

  void joint(const TiXmlElement* j, const std::string& where, const std::set<std::string>& links,
             std::string& typeOut) const {
    const char* type = j->Attribute("type");
    if (!type) fail(j, where + ": missing attribute 'type'");
    typeOut = type;
    static const std::set<std::string> types = {"revolute", "continuous", "prismatic",
                                                "fixed",    "floating",   "planar"};
    if (!types.count(typeOut))
      fail(j, where + ": unknown type " + quoted(typeOut) +
                  " (expected revolute, continuous, prismatic, fixed, floating or planar)");
    for (const char* end : {"parent", "child"}) {
      const TiXmlElement* e = j->FirstChildElement(end);
      const char* name = e ? e->Attribute("link") : nullptr;
      if (!name) fail(e ? e : j, where + ": missing <" + end + " link=\"...\">");
      if (!links.count(name))
        fail(e, where + " <" + end + ">: no link named " + quoted(name) + " in the file");
    }
    origin(j, where);
    for (const TiXmlElement* a = j->FirstChildElement("axis"); a; a = a->NextSiblingElement("axis"))
      vector(a, where, "xyz", 3, false);
    const TiXmlElement* limit = j->FirstChildElement("limit");
    if (limit) {
      scalar(limit, where, "lower", false, 1e300);
      scalar(limit, where, "upper", false, 1e300);
      scalar(limit, where, "effort", true, 1e300);
      scalar(limit, where, "velocity", true, 1e300);
    } else if (typeOut == "revolute" || typeOut == "prismatic") {
      fail(j, where + ": a " + typeOut + " joint needs a <limit> (lower, upper, effort, velocity)");
    }
    for (const TiXmlElement* d = j->FirstChildElement("dynamics"); d;
         d = d->NextSiblingElement("dynamics")) {
      scalar(d, where, "damping", false);
      scalar(d, where, "friction", false);
    }
    if (const TiXmlElement* s = j->FirstChildElement("safety_controller")) {
      scalar(s, where, "soft_lower_limit", false, 1e300);
      scalar(s, where, "soft_upper_limit", false, 1e300);
      scalar(s, where, "k_position", false, 1e300);
      scalar(s, where, "k_velocity", true, 1e300);
    }
    if (const TiXmlElement* c = j->FirstChildElement("calibration")) {
      scalar(c, where, "rising", false, 1e300);
      scalar(c, where, "falling", false, 1e300);
    }
    if (const TiXmlElement* m = j->FirstChildElement("mimic")) {
      if (!m->Attribute("joint")) fail(m, where + " <mimic>: missing attribute 'joint'");
      scalar(m, where, "multiplier", false);
      scalar(m, where, "offset", false);
    }
  }
};

}  // namespace

UrdfCounts checkUrdfText(const std::string& xml, const std::string& source) {
  const size_t nul = xml.find('\0');
  if (nul != std::string::npos)
    throw ModelError(source + ":" + std::to_string(lineAt(xml, nul)) + ": contains a NUL byte");
  const size_t bad = firstInvalidUtf8(xml);
  if (bad != std::string::npos)
    throw ModelError(source + ":" + std::to_string(lineAt(xml, bad)) +
                     ": not valid UTF-8 (byte offset " + std::to_string(bad) + ")");
  const size_t deep = tooDeep(xml);
  if (deep != std::string::npos)
    throw ModelError(source + ":" + std::to_string(lineAt(xml, deep)) +
                     ": elements nested more than " + std::to_string(kMaxUrdfNesting) +
                     " deep (a URDF needs six)");

  TiXmlDocument doc;
  doc.Parse(xml.c_str(), nullptr, TIXML_ENCODING_UTF8);
  if (doc.Error())
    throw ModelError(source + ":" + std::to_string(doc.ErrorRow()) +
                     ": not well-formed XML: " + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) throw ModelError(source + ": not a URDF: no <robot> element");
  Checker check{source};
  if (!robot->Attribute("name")) check.fail(robot, "<robot>: missing attribute 'name'");

  UrdfCounts counts;
  std::set<std::string> links, joints, materials;
  for (const TiXmlElement* m = robot->FirstChildElement("material"); m;
       m = m->NextSiblingElement("material")) {
    const char* name = m->Attribute("name");
    if (!name) check.fail(m, "<material>: missing attribute 'name'");
    if (!materials.insert(name).second)
      check.fail(m, "material " + quoted(name) + ": declared twice");
    check.material(m, "material " + quoted(name), counts);
  }
  for (const TiXmlElement* l = robot->FirstChildElement("link"); l;
       l = l->NextSiblingElement("link")) {
    const char* name = l->Attribute("name");
    if (!name) check.fail(l, "<link>: missing attribute 'name'");
    if (!links.insert(name).second) check.fail(l, "link " + quoted(name) + ": declared twice");
    check.link(l, "link " + quoted(name), counts);
    ++counts.links;
  }
  if (links.empty()) check.fail(robot, "<robot>: no <link>");
  // the tree: link → the joint whose child it is; parent link → its child links
  std::map<std::string, std::string> parentJointOf;
  std::map<std::string, std::vector<std::string>> childrenOf;
  for (const TiXmlElement* j = robot->FirstChildElement("joint"); j;
       j = j->NextSiblingElement("joint")) {
    const char* name = j->Attribute("name");
    if (!name) check.fail(j, "<joint>: missing attribute 'name'");
    if (!joints.insert(name).second) check.fail(j, "joint " + quoted(name) + ": declared twice");
    std::string type;
    check.joint(j, "joint " + quoted(name), links, type);
    const std::string parent = j->FirstChildElement("parent")->Attribute("link");
    const std::string child = j->FirstChildElement("child")->Attribute("link");
    if (parent == child)
      check.fail(j,
                 "joint " + quoted(name) + ": parent and child are the same link " + quoted(child));
    const auto [it, inserted] = parentJointOf.emplace(child, name);
    if (!inserted)
      check.fail(j, "link " + quoted(child) + ": child of joints " + quoted(it->second) + " and " +
                        quoted(name) + ": closed kinematic loops are not supported");
    childrenOf[parent].push_back(child);
    ++counts.joints;
  }
  // one root, and every link reached from it. urdfdom links its links to each other with shared
  // pointers before it looks for the root, and leaks them when the links form a loop and it
  // gives up: a document that is not a tree never reaches it.
  std::vector<std::string> roots;
  for (const std::string& l : links)
    if (!parentJointOf.count(l)) roots.push_back(l);
  if (roots.empty())
    check.fail(robot, "<robot>: no root link (every link is the child of a joint: a closed loop)");
  if (roots.size() > 1)
    check.fail(robot, "<robot>: links " + quoted(roots[0]) + " and " + quoted(roots[1]) +
                          " are both roots (no joint connects them)");
  std::set<std::string> reached{roots[0]};
  for (std::vector<std::string> stack{roots[0]}; !stack.empty();) {
    const std::string l = stack.back();
    stack.pop_back();
    for (const std::string& c : childrenOf[l])
      if (reached.insert(c).second) stack.push_back(c);
  }
  for (const std::string& l : links)
    if (!reached.count(l))
      check.fail(robot, "link " + quoted(l) + ": not connected to the root link " +
                            quoted(roots[0]) + " (its joints form a closed loop)");
  return counts;
}

}  // namespace colloco::detail
