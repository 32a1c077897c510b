#include "colloco/dynamics/crba.hpp"

#include "joint.hpp"
#include "sincos.hpp"

namespace colloco {

// Body frames: the composite inertia of subtree i and the force F_i = Ycrb_i S_i are carried up
// joint by joint. The placements come from the joint constants cached in Data, with the sines
// and cosines of all coordinates computed in one pass.
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q) {
  const int n = model.nbodies;
  detail::sinCosAll(q, data.sinq, data.cosq);
  Vec6 unusedAxis;
  for (int i = 0; i < n; ++i) {
    detail::placeBodyTrig<false>(model, data, i, q[i], data.sinq[i], data.cosq[i], unusedAxis);
    data.Ycrb[i] = model.inertia[i];
  }
  for (int i = n - 1; i >= 0; --i) {
    // F: force needed to accelerate subtree i along S_i, carried up to every ancestor j.
    Vec6 F = data.Ycrb[i] * data.S[i];
    data.M(i, i) = data.S[i].dot(F) + model.armature[i];
    int j = i;
    while (model.parent[j] >= 0) {
      F = data.liMi[j].actForce(F);
      j = model.parent[j];
      const double mij = data.S[j].dot(F);
      data.M(i, j) = mij;
      data.M(j, i) = mij;
    }
    const int p = model.parent[i];
    if (p >= 0) data.Ycrb[p] = data.Ycrb[p] + data.Ycrb[i].transformedBy(data.liMi[i]);
  }
  return data.M;
}

void choleskyFactor(const Model& model, Data& data) {
  MatX& H = data.Mfac;
  H = data.M;
  const int n = model.nbodies;
  for (int k = n - 1; k >= 0; --k) {
    for (int i = model.parent[k]; i >= 0; i = model.parent[i]) {
      const double a = H(k, i) / H(k, k);
      for (int j = i; j >= 0; j = model.parent[j]) H(i, j) -= a * H(k, j);
      H(k, i) = a;
    }
  }
}

namespace {
// Solves Lᵀ D L x = b in place for one column b, with L and D packed in H.
template <class Column>
void solveColumn(const Model& model, const MatX& H, Column&& b) {
  const int n = model.nbodies;
  for (int i = n - 1; i >= 0; --i) {
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) b[j] -= H(i, j) * b[i];
  }
  for (int i = 0; i < n; ++i) b[i] /= H(i, i);
  for (int i = 0; i < n; ++i) {
    for (int j = model.parent[i]; j >= 0; j = model.parent[j]) b[i] -= H(i, j) * b[j];
  }
}
}  // namespace

void choleskySolve(const Model& model, const Data& data, Eigen::Ref<VecX> b) {
  solveColumn(model, data.Mfac, b);
}

void choleskySolveColumns(const Model& model, const Data& data, Eigen::Ref<MatX> B) {
  for (int c = 0; c < B.cols(); ++c) solveColumn(model, data.Mfac, B.col(c));
}

}  // namespace colloco
