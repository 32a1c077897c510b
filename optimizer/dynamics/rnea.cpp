#include "colloco/dynamics/rnea.hpp"

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

namespace {

// The recursion in the bodies' frames. A revolute joint's motion subspace is [a; 0] and a
// prismatic one's [0; a] in the body's frame (a = model.axis[i]): the joint velocity and
// acceleration, the velocity-product term and the projection τ_i = Sᵀ f_i touch one half of the
// 6-vectors only. The parent's velocity and acceleration go through the rotation together (one
// 3×4 product), as do the two halves of the transmitted force on the way back.
template <bool kAcceleration>
void newtonEulerPasses(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                       const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>* a,
                       const std::vector<Vec6>* fext, VecX& out) {
  const int n = model.nbodies;
  const Vec6 a0 = detail::gravityOffset(model);
  using Mat34 = Eigen::Matrix<double, 3, 4>;
  using Mat32 = Eigen::Matrix<double, 3, 2>;
  detail::sinCosAll(q, data.sinq, data.cosq);
  Vec6 unusedAxis;
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig<false>(model, data, i, q[i], data.sinq[i], data.cosq[i], unusedAxis);
    const int p = model.parent[i];
    const SE3& X = data.liMi[i];
    Vec6& vi = data.v[i];
    Vec6& ai = data.ag[i];
    // the parent's velocity and acceleration in this body's frame: [Rᵀ w; Rᵀ (v − p × w)]
    Mat34 in;
    if (p >= 0) {
      const Vec6& vp = data.v[p];
      const Vec6& ap = data.ag[p];
      in.col(0) = vp.head<3>();
      in.col(1) = vp.tail<3>() - X.p.cross(vp.head<3>());
      in.col(2) = ap.head<3>();
      in.col(3) = ap.tail<3>() - X.p.cross(ap.head<3>());
    } else {
      in.leftCols<2>().setZero();
      in.col(2) = a0.head<3>();
      in.col(3) = a0.tail<3>() - X.p.cross(a0.head<3>());
    }
    Mat34 moved;
    moved.noalias() = X.R.transpose() * in;
    const Vec3& axis = model.axis[i];
    const Vec3 vJ = axis * v[i];
    if (model.jointType[i] == JointType::Revolute) {
      vi.head<3>() = moved.col(0) + vJ;
      vi.tail<3>() = moved.col(1);
      ai.head<3>() = moved.col(2) + vi.head<3>().cross(vJ);
      if constexpr (kAcceleration) ai.head<3>() += axis * (*a)[i];
      ai.tail<3>() = moved.col(3) + vi.tail<3>().cross(vJ);
    } else {
      vi.head<3>() = moved.col(0);
      vi.tail<3>() = moved.col(1) + vJ;
      ai.head<3>() = moved.col(2);
      ai.tail<3>() = moved.col(3) + vi.head<3>().cross(vJ);
      if constexpr (kAcceleration) ai.tail<3>() += axis * (*a)[i];
    }
    Vec6& fi = data.f[i];
    if (data.joint[i].massless) {
      fi.setZero();
    } else {
      // f = I ag + v ×* (I v), with I m = [Io m_ang + h × m_lin; mass m_lin − h × m_ang]
      const Data::OriginInertia& Y = data.Yo[i];
      const auto w = vi.head<3>();
      const auto vl = vi.tail<3>();
      Vec3 Lv, hv;
      Lv.noalias() = Y.Io * w;
      Lv += Y.h.cross(vl);
      hv = Y.mass * vl - Y.h.cross(w);
      fi.head<3>().noalias() = Y.Io * ai.head<3>();
      fi.head<3>() += Y.h.cross(ai.tail<3>()) + w.cross(Lv) + vl.cross(hv);
      fi.tail<3>() = Y.mass * ai.tail<3>() - Y.h.cross(ai.head<3>()) + w.cross(hv);
    }
    if (fext) fi -= (*fext)[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    const Vec6& fi = data.f[i];
    const Vec3& axis = model.axis[i];
    double tau =
        model.jointType[i] == JointType::Revolute ? axis.dot(fi.head<3>()) : axis.dot(fi.tail<3>());
    if constexpr (kAcceleration) tau += model.armature[i] * (*a)[i];
    out[i] = tau;
    const int p = model.parent[i];
    if (p >= 0) {
      // the force in the parent's frame: [R n + p × (R f); R f]
      const SE3& X = data.liMi[i];
      Mat32 in;
      in.col(0) = fi.head<3>();
      in.col(1) = fi.tail<3>();
      Mat32 moved;
      moved.noalias() = X.R * in;
      Vec6& fp = data.f[p];
      fp.head<3>() += moved.col(0) + X.p.cross(moved.col(1));
      fp.tail<3>() += moved.col(1);
    }
  }
}

}  // namespace

const VecX& rnea(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                 const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& a,
                 const std::vector<Vec6>* fext) {
  newtonEulerPasses<true>(model, data, q, v, &a, fext, data.tau);
  return data.tau;
}

const VecX& nonLinearEffects(const Model& model, Data& data, const Eigen::Ref<const VecX>& q,
                             const Eigen::Ref<const VecX>& v) {
  newtonEulerPasses<false>(model, data, q, v, nullptr, nullptr, data.nle);
  return data.nle;
}

const VecX& gravityForces(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const Vec6 a0 = detail::gravityOffset(model);
  detail::sinCosAll(q, data.sinq, data.cosq);
  Vec6 unusedAxis;
  for (int i = 0; i < model.nbodies; ++i) {
    detail::placeBodyTrig<false>(model, data, i, q[i], data.sinq[i], data.cosq[i], unusedAxis);
    data.ag[i] = data.oMi[i].actInvMotion(a0);
    data.f[i] = model.inertia[i] * data.ag[i];
  }
  for (int i = model.nbodies - 1; i >= 0; --i) {
    data.nle[i] = data.S[i].dot(data.f[i]);
    const int p = model.parent[i];
    if (p >= 0) data.f[p] += data.liMi[i].actForce(data.f[i]);
  }
  return data.nle;
}

Vec6 pointForceOnBody(const Model& model, const Data& data, int frame, const Vec3& f) {
  const Frame& fr = model.frames[frame];
  Vec6 out;
  const Vec3 fBody = data.oMi[fr.body].R.transpose() * f;
  out.tail<3>() = fBody;
  out.head<3>() = fr.placement.p.cross(fBody);
  return out;
}

}  // namespace colloco
