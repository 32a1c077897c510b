// colloco's sparse LDLᵀ (colloco/nlp/sparse_ldl.hpp) as Ipopt's linear solver. Internal to
// optimizer/nlp.
//
// Ipopt 3.11 (Debian) is built with MUMPS and a loader for the HSL solvers; the loader accepts
// user-supplied routines for MA27's interface (LSL_setMA27). We supply our own routines behind
// that interface, so `linear_solver ma27` runs colloco's factorization; no HSL code is involved
// and Ipopt's output names the interface ("ma27"). MUMPS remains available as
// `linear_solver mumps`.
//
// MA27's arrays carry no room for our factor object, so MA27AD creates one in a per-thread
// registry and writes its handle into IKEEP (which Ipopt keeps for the solver's lifetime); the
// registry is emptied when the enclosing NativeLinearSolverScope ends. A stale or foreign handle
// is reported as an error, never dereferenced.
#pragma once

namespace colloco::detail {

/// Installs the routines (once per process) and owns the factor objects created while it lives.
/// Scopes nest; the outermost one frees the factors when it ends.
class NativeLinearSolverScope {
 public:
  NativeLinearSolverScope();
  ~NativeLinearSolverScope();
  NativeLinearSolverScope(const NativeLinearSolverScope&) = delete;
  NativeLinearSolverScope& operator=(const NativeLinearSolverScope&) = delete;
};

}  // namespace colloco::detail
