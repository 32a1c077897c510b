#include "bullet_dynamics.hpp"

#include <stdexcept>
#include <string>

#include "bullet_inverse_dynamics_api.hpp"

namespace colloco::bullet {

namespace bid = btInverseDynamicsBullet3;

struct BulletDynamics::Impl {
  explicit Impl(int n) : q(n), u(n), dotU(n), tau(n), M(n, n) {}
  bid::MultiBodyTree tree;
  bid::vecx q, u, dotU, tau;
  bid::matxx M;
};

namespace {
bid::vec3 toBullet(const Vec3& v) {
  return bid::vec3(v.x(), v.y(), v.z());
}
bid::mat33 toBullet(const Mat3& m) {
  return bid::mat33(m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1),
                    m(2, 2));
}
}  // namespace

BulletDynamics::BulletDynamics(const Model& model)
    : impl_(std::make_unique<Impl>(model.nv)), nv_(model.nv) {
  bid::MultiBodyTree& tree = impl_->tree;
  tree.setAcceptInvalidMassParameters(true);  // the floating base's virtual bodies are massless
  int roots = 0;
  for (int i = 0; i < model.nbodies; ++i) roots += model.parent[i] < 0 ? 1 : 0;
  const bool worldBody = roots != 1 || model.parent[0] >= 0;
  const int offset = worldBody ? 1 : 0;
  const bid::vec3 zero(0.0, 0.0, 0.0);
  const bid::mat33 identity(1, 0, 0, 0, 1, 0, 0, 0, 1), zero33(0, 0, 0, 0, 0, 0, 0, 0, 0);
  if (worldBody && tree.addBody(0, -1, bid::FIXED, zero, identity, bid::vec3(1, 0, 0), 0.0, zero,
                                zero33, 0, nullptr) != 0)
    throw std::runtime_error("Bullet refused the world body of model " + model.name);
  for (int i = 0; i < model.nbodies; ++i) {
    const SE3& X = model.jointPlacement[i];
    const Inertia& I = model.inertia[i];
    // Bullet takes the inertia about the body frame's origin: Ic + m (|c|² 1 − c cᵀ)
    const Mat3 Io = I.inertiaCom +
                    I.mass * (I.com.squaredNorm() * Mat3::Identity() - I.com * I.com.transpose());
    const int parent = model.parent[i] >= 0 ? model.parent[i] + offset : (worldBody ? 0 : -1);
    const bid::JointType type =
        model.jointType[i] == JointType::Revolute ? bid::REVOLUTE : bid::PRISMATIC;
    if (tree.addBody(i + offset, parent, type, toBullet(X.p), toBullet(Mat3(X.R.transpose())),
                     toBullet(model.axis[i]), I.mass, toBullet(I.com), toBullet(Io), 0,
                     nullptr) != 0)
      throw std::runtime_error("Bullet refused body " + model.bodyName[i] + " of model " +
                               model.name);
  }
  if (tree.finalize() != 0) throw std::runtime_error("Bullet could not build model " + model.name);
  if (tree.numDoFs() != model.nv)
    throw std::runtime_error("Bullet's tree of model " + model.name + " has " +
                             std::to_string(tree.numDoFs()) + " coordinates, not " +
                             std::to_string(model.nv));
  tree.setGravityInWorldFrame(toBullet(model.gravity));
}

BulletDynamics::~BulletDynamics() = default;

void BulletDynamics::setState(const VecX& q, const VecX& v, const VecX& a) {
  for (int i = 0; i < nv_; ++i) {
    impl_->q[i] = q[i];
    impl_->u[i] = v[i];
    impl_->dotU[i] = a[i];
  }
}

void BulletDynamics::inverseDynamics() {
  if (impl_->tree.calculateInverseDynamics(impl_->q, impl_->u, impl_->dotU, &impl_->tau) != 0)
    throw std::runtime_error("Bullet's inverse dynamics failed");
}

void BulletDynamics::massMatrix() {
  if (impl_->tree.calculateMassMatrix(impl_->q, &impl_->M) != 0)
    throw std::runtime_error("Bullet's mass matrix failed");
}

VecX BulletDynamics::tau() const {
  VecX out(nv_);
  for (int i = 0; i < nv_; ++i) out[i] = impl_->tau[i];
  return out;
}

MatX BulletDynamics::M() const {
  MatX out(nv_, nv_);
  for (int i = 0; i < nv_; ++i)
    for (int j = 0; j < nv_; ++j) out(i, j) = impl_->M(i, j);
  return out;
}

}  // namespace colloco::bullet
