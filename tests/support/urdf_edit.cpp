#include "urdf_edit.hpp"

#include <cstdio>
#include <regex>
#include <stdexcept>

namespace colloco::test {

std::string withJointDynamics(const std::string& urdf,
                              const std::function<std::pair<double, double>(int)>& values) {
  std::string out;
  size_t pos = 0;
  int k = 0;
  while (true) {
    const size_t open = urdf.find("<joint", pos);
    if (open == std::string::npos) break;
    const size_t close = urdf.find("</joint>", open);
    if (close == std::string::npos) throw std::invalid_argument("withJointDynamics: no </joint>");
    const size_t tagEnd = urdf.find('>', open);
    const std::string tag = urdf.substr(open, tagEnd - open);
    out += urdf.substr(pos, close - pos);
    if (tag.find("type=\"fixed\"") == std::string::npos) {
      if (urdf.substr(open, close - open).find("<dynamics") != std::string::npos)
        throw std::invalid_argument("withJointDynamics: joint already has <dynamics>");
      const auto [d, f] = values(k++);
      char buf[128];
      std::snprintf(buf, sizeof(buf), "<dynamics damping=\"%.17g\" friction=\"%.17g\"/>", d, f);
      out += buf;
    }
    pos = close;
  }
  out += urdf.substr(pos);
  return out;
}

std::string withScaledMasses(const std::string& urdf, double factor) {
  // value="...", ixx="..." etc. inside <mass .../> and <inertia .../> tags only
  static const std::regex tag("<(mass|inertia)\\b[^>]*>");
  static const std::regex attribute("\\b(value|ixx|ixy|ixz|iyy|iyz|izz)=\"([^\"]*)\"");
  std::string out;
  auto last = urdf.cbegin();
  for (auto it = std::sregex_iterator(urdf.begin(), urdf.end(), tag); it != std::sregex_iterator();
       ++it) {
    out.append(last, urdf.cbegin() + it->position());
    const std::string t = it->str();
    std::string scaled;
    auto tl = t.cbegin();
    for (auto a = std::sregex_iterator(t.begin(), t.end(), attribute); a != std::sregex_iterator();
         ++a) {
      scaled.append(tl, t.cbegin() + a->position());
      char buf[64];
      std::snprintf(buf, sizeof(buf), "%.17g", std::stod((*a)[2].str()) * factor);
      scaled += (*a)[1].str() + "=\"" + buf + "\"";
      tl = t.cbegin() + a->position() + a->length();
    }
    scaled.append(tl, t.cend());
    out += scaled;
    last = urdf.cbegin() + it->position() + it->length();
  }
  out.append(last, urdf.cend());
  return out;
}

}  // namespace colloco::test
