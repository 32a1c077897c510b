// Checks a URDF document before urdfdom reads it. urdfdom drops an element whose number it
// cannot parse (a <mass value="abc"> loses the link's whole <inertial>) and reports through
// console_bridge, whose log call uses the message as a printf format; colloco silences that
// logger, so this check is where the reasons come from.
#pragma once

#include <set>
#include <string>

namespace colloco::detail {

/// Deepest element nesting a URDF may have (a URDF is at most six levels deep: robot, link,
/// visual, geometry, mesh); deeper documents are refused before TinyXML's recursive parser
/// sees them.
constexpr int kMaxUrdfNesting = 64;

/// Counts of what the document declares, for comparison with what urdfdom built.
struct UrdfCounts {
  size_t links = 0;
  size_t joints = 0;
  /// Names of the materials given a <color> somewhere (top-level or inside a <visual>): urdfdom
  /// gives a material without one the colour black, which the model replaces by its default.
  std::set<std::string> coloredMaterials;
};

/// Throws ModelError "SOURCE:LINE: element: reason" unless `xml` is valid UTF-8 without NUL
/// bytes, nests at most kMaxUrdfNesting elements, is well-formed XML with a <robot> root, and
/// every element urdfdom reads is complete: names present and unique, joint types known, parent
/// and child links declared, every numeric attribute a finite number (the right count of them
/// for vectors) with magnitude at most 1e9 outside <limit>, <safety_controller> and
/// <calibration>; every <visual> <material> has a name; and the joints connect the links into one
/// tree (one root link, each other link the child of one joint and reached from the root).
UrdfCounts checkUrdfText(const std::string& xml, const std::string& source);

}  // namespace colloco::detail
