#include "random_tree.hpp"

#include <sstream>

namespace colloco::test {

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

VecX randomVector(std::mt19937& rng, int n, double lo, double hi) {
  VecX x(n);
  for (int i = 0; i < n; ++i) x[i] = uniform(rng, lo, hi);
  return x;
}

}  // namespace colloco::test
