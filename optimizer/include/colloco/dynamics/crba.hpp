// Composite rigid-body algorithm and the tree-sparse factorization of the mass matrix.
#pragma once

#include "colloco/dynamics/data.hpp"

namespace colloco {

/// Joint-space mass matrix M(q) [kg·m², kg·m, kg] into data.M (nv × nv, both triangles;
/// entries between bodies on different branches are left as they are, structurally zero), with
/// the armature on the diagonal. Fills data.liMi (not oMi: call forwardKinematics for world
/// placements).
const MatX& crba(const Model& model, Data& data, const Eigen::Ref<const VecX>& q);

/// Factorizes data.M as Lᵀ D L (Featherstone's LTDL, exploiting the tree's sparsity: L(i, j) is
/// non-zero only when j is an ancestor of i) into data.Mfac. Call crba first.
void choleskyFactor(const Model& model, Data& data);
/// Solves M x = b in place (b of dim nv) with the factor of choleskyFactor.
void choleskySolve(const Model& model, const Data& data, Eigen::Ref<VecX> b);
/// Solves M X = B in place, column by column (B with nv rows).
void choleskySolveColumns(const Model& model, const Data& data, Eigen::Ref<MatX> B);

}  // namespace colloco
