#pragma once
// Sparse LDLᵀ factorization of symmetric, possibly indefinite matrices, built for the KKT
// systems of interior-point methods (Ipopt uses it through its MA27 interface; see
// ipopt_linear_solver.hpp).
//
//   P A Pᵀ = L D Lᵀ,   L unit lower triangular, D diagonal (1×1 pivots only),
//
// with a fill-reducing permutation P chosen once (approximate minimum degree, Eigen's AMD) and
// kept for every later factorization with the same pattern: no pivoting at factorization time.
// An indefinite matrix with zero diagonal entries (the constraint rows of a KKT matrix) has no
// such factorization in an arbitrary order, so the order is fixed up: a row whose diagonal is
// zero in the first factorization is eliminated only after all its (non-dense) neighbours with a
// non-zero diagonal, so that each leading block holds whole constraint rows over their
// variables and is non-singular when the (1,1) block is positive definite and the Jacobian has
// full rank. By Sylvester's law of inertia the
// signs of D are the inertia of A; a pivot smaller than the pivot tolerance times the largest
// entry of its row of A makes the factorization report `Singular`, and the interior-point
// method then
// regularises the matrix (Ipopt adds δ_w I and −δ_c I) and factorizes again.
//
// Left-looking supernodal algorithm: columns of L with the same rows below (fundamental
// supernodes) are stored and factorized as dense panels, updated from their descendants through
// a dense product; the structure is fixed with the order and computed once. All memory is
// sized at the first factorization; later factorizations and solves do not allocate.

#include <array>
#include <vector>

namespace colloco {

class SparseLdl {
 public:
  enum class Status { Ok, Singular };

  /// Sets the pattern of the n×n symmetric matrix: nnz triplets (rows[t], cols[t]) with indices
  /// starting at `indexBase` (0 or 1), in either triangle; duplicates are summed. Throws
  /// std::invalid_argument on an index out of range.
  void analyze(int n, int nnz, const int* rows, const int* cols, int indexBase = 0);

  /// Factorizes the matrix whose triplet values (length nnz, in the order given to analyze())
  /// are `values`. The first call also chooses the ordering (it needs to know which diagonal
  /// entries are zero). Returns Singular, leaving the factor unusable, when a pivot is tiny.
  Status factorize(const double* values);

  /// Solves A x = b in place: rhs (length n) holds b on entry and x on return.
  void solve(double* rhs) const;

  /// Negative entries of D after a successful factorization: the number of negative
  /// eigenvalues of A.
  int negativeEigenvalues() const { return negative_; }
  /// Strictly lower non-zeros of L (0 before the first factorization).
  long factorNonZeros() const { return ordered_ ? lp_[n_] : 0; }
  int dimension() const { return n_; }
  /// Whether the last factorize() succeeded (solve() needs it).
  bool factorized() const { return factorized_; }

  /// A pivot d_k is tiny, and the matrix reported singular, when |d_k| <= tolerance × the
  /// largest entry of row k of P A Pᵀ. Default 1e-14.
  void setPivotTolerance(double tolerance) { pivotTolerance_ = tolerance; }
  double pivotTolerance() const { return pivotTolerance_; }

 private:
  void order(const double* values);
  void symbolic();
  // Counting sort of the triplets by column of P A Pᵀ, the larger (upper triangle) or smaller
  // (lower triangle) of each entry's permuted indices: ptr (n + 1) and the triplets in order.
  void bucketTriplets(bool byLarger, std::vector<int>& ptr, std::vector<int>& triplets) const;

  int n_ = 0, nnz_ = 0;
  std::vector<int> tripletRow_, tripletCol_;  // 0-based
  // symmetric adjacency of the pattern without the diagonal (CSC, both triangles)
  std::vector<int> adjPtr_, adjIdx_;
  bool ordered_ = false;
  std::vector<int> perm_, iperm_;  // new index k holds old index perm_[k]
  // upper triangle of P A Pᵀ by column: for column k, rows colRow_[e] <= k of its entries
  // colPtr_[k]..colPtr_[k+1]-1 (the pattern of the elimination tree)
  std::vector<int> colPtr_, colRow_;
  std::vector<int> parent_, lp_, li_;  // elimination tree; rows of L by column
  std::vector<int> lnz_, flag_;
  // supernodes: columns snStart_[s] .. snStart_[s+1]-1, rows snRows_[snRowPtr_[s] ..) (own
  // columns first, then the rows below, ascending), a dense column-major panel at
  // panel_[snPanelPtr_[s]]; colSn_: the supernode of each column
  std::vector<int> snStart_, snRowPtr_, snRows_, colSn_;
  std::vector<long> snPanelPtr_;
  std::vector<double> panel_;
  // updates of supernode s: {descendant, first, last} for s in updPtr_[s] .. updPtr_[s+1]-1
  std::vector<int> updPtr_;
  std::vector<std::array<int, 3>> upd_;
  // updates' rows: their places in the target's panel (updRel_[updRelPtr_[u] ..), per update)
  std::vector<int> updRelPtr_, updRel_;
  // lower triangle of P A Pᵀ by column k: entries lowPtr_[k] .. lowPtr_[k+1]-1, the value of
  // triplet lowTriplet_[e] added at panel_[lowDest_[e]]
  std::vector<int> lowPtr_, lowTriplet_;
  std::vector<long> lowDest_;
  std::vector<int> tripletRowP_, tripletColP_;  // the triplets' rows and columns in P A Pᵀ
  // d_: D; update_: one column of an update; scale_: D times a row of L, for one supernode
  std::vector<double> d_, update_, scale_, rowMax_;
  mutable std::vector<double> work_;
  int negative_ = 0;
  bool factorized_ = false;
  double pivotTolerance_ = 1e-14;
};

}  // namespace colloco
