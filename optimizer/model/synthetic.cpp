#include "colloco/model/synthetic.hpp"

#include <sstream>

namespace colloco {

namespace {
double uniform(std::mt19937& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

void inertial(std::ostringstream& out, std::mt19937& rng) {
  const double mass = uniform(rng, 0.2, 3.0);
  // principal moments satisfying the triangle inequality, then a random orientation
  const double a = uniform(rng, 0.005, 0.05), b = uniform(rng, 0.005, 0.05);
  const double c = uniform(rng, std::abs(a - b) + 0.001, a + b - 0.001);
  // MuJoCo diagonalizes a full inertia matrix iteratively (about 1e-12 accurate), so the principal
  // axes are given through the origin's rpy and the moments on the diagonal: both engines then read
  // the same numbers exactly.
  out << "    <inertial><origin xyz=\"" << uniform(rng, -0.1, 0.1) << " " << uniform(rng, -0.1, 0.1)
      << " " << uniform(rng, -0.2, 0.0) << "\" rpy=\"" << uniform(rng, -1.5, 1.5) << " "
      << uniform(rng, -1.5, 1.5) << " " << uniform(rng, -1.5, 1.5) << "\"/>\n"
      << "      <mass value=\"" << mass << "\"/>\n"
      << "      <inertia ixx=\"" << a << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << b
      << "\" iyz=\"0\" izz=\"" << c << "\"/></inertial>\n";
}
}  // namespace

std::string randomTreeUrdf(std::mt19937& rng, const RandomTreeOptions& options,
                           const std::string& name) {
  std::ostringstream out;
  out.precision(17);
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n";
  out << "  <link name=\"root\">\n";
  inertial(out, rng);
  out << "  </link>\n";
  for (int k = 1; k <= options.links; ++k) {
    out << "  <link name=\"link" << k << "\">\n";
    inertial(out, rng);
    out << "  </link>\n";
  }
  for (int k = 1; k <= options.links; ++k) {
    const int parent = std::uniform_int_distribution<int>(0, k - 1)(rng);
    const double r = uniform(rng, 0.0, 1.0);
    const char* type = r < options.fixedFraction                               ? "fixed"
                       : r < options.fixedFraction + options.prismaticFraction ? "prismatic"
                                                                               : "revolute";
    Vec3 axis(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    axis.normalize();
    out << "  <joint name=\"joint" << k << "\" type=\"" << type << "\">\n"
        << "    <parent link=\""
        << (parent == 0 ? std::string("root") : "link" + std::to_string(parent))
        << "\"/><child link=\"link" << k << "\"/>\n"
        << "    <origin xyz=\"" << uniform(rng, -0.3, 0.3) << " " << uniform(rng, -0.3, 0.3) << " "
        << uniform(rng, -0.4, 0.0) << "\" rpy=\"" << uniform(rng, -1.5, 1.5) << " "
        << uniform(rng, -1.5, 1.5) << " " << uniform(rng, -1.5, 1.5) << "\"/>\n"
        << "    <axis xyz=\"" << axis.x() << " " << axis.y() << " " << axis.z() << "\"/>\n";
    if (std::string(type) != "fixed") {
      out << "    <limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"10\"/>\n";
    }
    out << "  </joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

std::string randomChainUrdf(std::mt19937& rng, int joints, const std::string& name) {
  std::ostringstream out;
  out.precision(17);
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n  <link name=\"root\">\n";
  inertial(out, rng);
  out << "  </link>\n";
  for (int k = 1; k <= joints; ++k) {
    out << "  <link name=\"link" << k << "\">\n";
    inertial(out, rng);
    out << "  </link>\n";
    Vec3 axis(uniform(rng, -1, 1), uniform(rng, -1, 1), uniform(rng, -1, 1));
    axis.normalize();
    out << "  <joint name=\"joint" << k << "\" type=\"revolute\">\n    <parent link=\""
        << (k == 1 ? std::string("root") : "link" + std::to_string(k - 1))
        << "\"/><child link=\"link" << k << "\"/>\n    <origin xyz=\"0.02 0.01 -0.25\" rpy=\""
        << uniform(rng, -0.5, 0.5) << " " << uniform(rng, -0.5, 0.5) << " 0\"/>\n    <axis xyz=\""
        << axis.x() << " " << axis.y() << " " << axis.z()
        << "\"/>\n    <limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"10\"/>\n  "
           "</joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

std::string quadrupedTreeUrdf(const std::string& name) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\"?>\n<robot name=\"" << name << "\">\n"
      << "  <link name=\"trunk\"><inertial><mass value=\"1.2\"/><inertia ixx=\"0.002\" ixy=\"0\" "
         "ixz=\"0\" iyy=\"0.006\" iyz=\"0\" izz=\"0.007\"/></inertial></link>\n";
  const char* legs[4] = {"fl", "fr", "hl", "hr"};
  for (int l = 0; l < 4; ++l) {
    const double x = l < 2 ? 0.065 : -0.065, y = l % 2 == 0 ? 0.0625 : -0.0625;
    const std::string leg = legs[l];
    auto link = [&](const std::string& n, double m, double z) {
      out << "  <link name=\"" << leg << "_" << n << "\"><inertial><origin xyz=\"0 0 " << z
          << "\"/><mass value=\"" << m << "\"/><inertia ixx=\"" << 1e-4 * m * 10
          << "\" ixy=\"0\" ixz=\"0\" iyy=\"" << 1e-4 * m * 10 << "\" iyz=\"0\" izz=\""
          << 2e-5 * m * 10 << "\"/></inertial></link>\n";
    };
    auto joint = [&](const std::string& n, const std::string& parent, const std::string& child,
                     const std::string& xyz, const char* axis) {
      out << "  <joint name=\"" << leg << "_" << n << "\" type=\"revolute\"><parent link=\""
          << parent << "\"/><child link=\"" << child << "\"/><origin xyz=\"" << xyz
          << "\"/><axis xyz=\"" << axis
          << "\"/><limit lower=\"-2\" upper=\"2\" effort=\"1\" velocity=\"5\"/></joint>\n";
    };
    link("hip", 0.05, 0.0);
    link("thigh", 0.06, -0.035);
    link("shank", 0.03, -0.03);
    out << "  <link name=\"" << leg << "_foot\"/>\n";
    std::ostringstream hip;
    hip << x << " " << y << " 0";
    joint("rotator", "trunk", leg + "_hip", hip.str(), "0 1 0");
    joint("elevator", leg + "_hip", leg + "_thigh", "0 0 0", "1 0 0");
    joint("knee", leg + "_thigh", leg + "_shank", "0 0 -0.0695", "0 1 0");
    out << "  <joint name=\"" << leg << "_foot_fixed\" type=\"fixed\"><parent link=\"" << leg
        << "_shank\"/><child link=\"" << leg << "_foot\"/><origin xyz=\"0 0 -0.065\"/></joint>\n";
  }
  out << "</robot>\n";
  return out.str();
}

VecX randomVector(std::mt19937& rng, int n, double lo, double hi) {
  VecX x(n);
  for (int i = 0; i < n; ++i) x[i] = uniform(rng, lo, hi);
  return x;
}

}  // namespace colloco
