// URDF elements for hand-built test models: a link with a rotated, off-centre inertia and a
// joint with an origin, an axis and limits.
#pragma once

#include <string>

namespace colloco::test {

/// A link of `mass` [kg] whose centre of mass is at `com` ("x y z" [m]) and whose principal
/// inertias (0.02, 0.03, 0.015 kg·m²) are turned by rpy (0.4, -0.2, 0.9).
inline std::string massiveLink(const std::string& name, double mass, const std::string& com) {
  return "<link name=\"" + name + "\"><inertial><origin xyz=\"" + com +
         "\" rpy=\"0.4 -0.2 0.9\"/><mass value=\"" + std::to_string(mass) +
         "\"/><inertia ixx=\"0.02\" iyy=\"0.03\" izz=\"0.015\" ixy=\"0\" ixz=\"0\" "
         "iyz=\"0\"/></inertial></link>";
}

/// A joint of `type` from `parent` to `child` at origin xyz / rpy ("a b c") about `axis`, with
/// limits ±3, effort and velocity 10.
inline std::string urdfJoint(const std::string& name, const std::string& type,
                             const std::string& parent, const std::string& child,
                             const std::string& xyz, const std::string& rpy,
                             const std::string& axis) {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><origin xyz=\"" + xyz + "\" rpy=\"" + rpy +
         "\"/><axis xyz=\"" + axis +
         "\"/><limit lower=\"-3\" upper=\"3\" effort=\"10\" velocity=\"10\"/></joint>";
}

}  // namespace colloco::test
