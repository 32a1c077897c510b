// Hill-type muscles as in Stelzer & von Stryk (Section II-C): force–velocity, tension–length and
// activation dynamics, muscle paths through moment arms, active and passive joint torques.
//
//   F_i = F_iso,i · f_AD(γ_i) · f_TL(l_i) · f_FV(v_i)            muscle force [N]
//   τ_a,j = Σ_i d_ij(q_j) F_i                                     active torque at joint j [N·m]
//   γ̇_i = b2 (b3 u_i − γ_i)                                      calcium dynamics, u_i ∈ [0, 1]
//
// Muscle paths: the moment arm d_ij(q_j) of muscle i about joint j depends on that joint's
// coordinate only. The musculotendon length changes by −d_ij dq_j (virtual work: τ q̇ = −F l̇);
// a fraction ρ_i of that change is taken up by the fibres (the rest by the tendon), so
//   l_i(q) = l_opt,i − ρ_i Σ_j ∫_{q_ref,ij}^{q_j} d_ij(s) ds,   v_i = −ρ_i Σ_j d_ij(q_j) q̇_j,
// with the fibres at their optimal length l_opt,i = 1.1 l0_i at the reference posture q_ref,i.
#pragma once

#include <limits>
#include <string>
#include <vector>

#include "colloco/dynamics/spatial.hpp"
#include "colloco/model/model.hpp"

namespace colloco {

/// A muscle file that cannot be used: the message names the file, the key and the reason.
class MuscleError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// ---- the paper's relations, with their first derivatives -----------------------------------

/// Force–velocity factor f_FV(v) (paper eq. II-C.1). v: fibre velocity [m/s], positive when
/// lengthening; vmax < 0: maximum contraction velocity. f_FV(0) = 1, f_FV(vmax) = 0,
/// f_FV → 1.33 for fast lengthening. Clamped at 0 below vmax. dfdv: ∂f/∂v.
double forceVelocity(double v, double vmax, double c3, double c4, double* dfdv = nullptr);
/// Tension–length factor f_TL(l) (paper eq. II-C.2), peak 1 at l = 1.1 l0. dfdl: ∂f/∂l.
double tensionLength(double l, double l0, double c1, double c2, double* dfdl = nullptr);
/// Activation factor f_AD(γ) = (b1 γ)³ / (1 + (b1 γ)³), γ ≥ 0 (0 below). dfdg: ∂f/∂γ.
double activationFactor(double gamma, double b1, double* dfdg = nullptr);
/// ∂²f_AD/∂γ² (0 for γ <= 0).
double activationFactorSecondDerivative(double gamma, double b1);
/// ∂²f_FV/∂v² (0 where f_FV is clamped; at v = 0, the shortening branch's).
double forceVelocitySecondDerivative(double v, double vmax, double c3, double c4);
/// ∂²f_TL/∂l² (at l = 1.1 l0, the short branch's).
double tensionLengthSecondDerivative(double l, double l0, double c1, double c2);

/// Moment arm of one muscle about one joint: d(q) = sign · r(q), with r constant
/// (rMin == rMax) or r(q) = rMax cos(s (q − qAtMax)), s = acos(rMin / rMax) / (qAtMin − qAtMax),
/// the form Geyer & Herr use for the knee.
struct MomentArm {
  int joint = -1;       ///< model joint index
  double sign = 1.0;    ///< +1: the muscle drives q positive
  double rMax = 0.0;    ///< [m]
  double rMin = 0.0;    ///< [m], = rMax for a constant arm
  double qAtMax = 0.0;  ///< joint coordinate of the largest arm [rad]
  double qAtMin = 0.0;  ///< joint coordinate of the smallest arm [rad]
  double qRef = 0.0;    ///< reference coordinate: fibre at optimal length there

  /// d(q) [m] and optionally ∂d/∂q.
  double arm(double q, double* dd = nullptr) const;
  /// ∂²d/∂q² [m/rad²] (0 for a constant arm).
  double curvature(double q) const;
  /// ∫_{qRef}^{q} d(s) ds [m].
  double excursion(double q) const;
  /// d(q) [m], ∂d/∂q into *dd and ∫_{qRef}^{q} d(s) ds [m] into *excursion, from one sine and
  /// cosine of the phase (what arm() and excursion() return, with fewer transcendentals).
  double evaluate(double q, double* dd, double* excursion) const;

  /// The constants of r(q), s and sin(s (qRef − qAtMax)), with the values of rMin, rMax, qAtMin,
  /// qAtMax and qRef they were computed from. loadMuscles fills them (cacheConstants()); arm(),
  /// excursion() and evaluate() use them only while those five fields are unchanged and compute
  /// s (an acos) on each call otherwise, so a MomentArm set up or edited by hand stays correct.
  struct Constants {
    double rMin = std::numeric_limits<double>::quiet_NaN();  ///< NaN: nothing cached
    double rMax = 0.0, qAtMin = 0.0, qAtMax = 0.0, qRef = 0.0;
    double rate = 0.0;       ///< s = acos(rMin / rMax) / (qAtMin − qAtMax)
    double sineAtRef = 0.0;  ///< sin(s (qRef − qAtMax))
  };
  Constants cached;
  /// Computes `cached` from the current fields.
  void cacheConstants();
};

/// A point of a muscle's drawn path, fixed in a model frame.
struct MusclePathPoint {
  std::string frame;          ///< name of a frame of the model (every URDF link is one)
  Vec3 point = Vec3::Zero();  ///< position in that frame [m]
};

struct MuscleParameters {
  std::string name;
  double maxIsometricForce = 0.0;  ///< F_iso [N]
  double optimalLength = 0.0;      ///< l_opt = 1.1 l0 [m]
  double maxVelocity = 0.0;        ///< v_max < 0 [m/s]
  double c3 = 0.25, c4 = 0.05;     ///< force–velocity shape
  double fibreFraction = 1.0;      ///< ρ: share of the musculotendon length change in the fibres
  std::vector<MomentArm> arms;
  /// Where the muscle is drawn: origin, via points and insertion, each a point in a model frame
  /// (a URDF link or an added frame). For pictures only: the dynamics use the moment arms.
  /// Empty: the muscle is not drawn.
  std::vector<MusclePathPoint> path;
};

/// Passive joint torque τ_p(q, q̇) = k1 e^{−k2 (q − qLow)} − k3 e^{−k4 (qUp − q)} − damping q̇:
/// soft stops near the ends of the range (a double-exponential joint-limit moment) and damping.
struct PassiveTorque {
  int joint = -1;
  double k1 = 0.0, k2 = 0.0, qLow = 0.0;
  double k3 = 0.0, k4 = 0.0, qUp = 0.0;
  double damping = 0.0;
  /// τ_p [N·m], with ∂τ/∂q and ∂τ/∂q̇.
  double torque(double q, double qd, double* dq = nullptr, double* dqd = nullptr) const;
  /// ∂²τ_p/∂q² (the other second derivatives vanish: τ_p is linear in q̇).
  double curvature(double q) const;
};

/// The constant description of a model's muscles.
struct MuscleModel {
  std::vector<MuscleParameters> muscles;
  std::vector<PassiveTorque> passive;
  double b1 = 7.0, b2 = 7.0, b3 = 1.0;  ///< activation dynamics
  double c1 = 0.017, c2 = 0.015;        ///< tension–length shape
  int nv = 0;                           ///< joints of the skeleton
  std::string sourceFile;

  int size() const { return static_cast<int>(muscles.size()); }
  int index(const std::string& name) const;
};

/// Reads a muscle file (YAML, see models/kick_leg/muscles.yaml) for `model`. Throws
/// InputFileError (colloco/util/yaml_reader.hpp) naming the file, the line, the key and what was
/// expected.
MuscleModel loadMuscles(const std::string& path, const Model& model);
/// The same from the text of a muscle file; `file` is used in messages.
MuscleModel parseMuscles(const std::string& text, const std::string& file, const Model& model);

/// Workspace and results of muscleTorques for one MuscleModel.
struct MuscleData {
  explicit MuscleData(const MuscleModel& mm);
  VecX length, velocity, force;  ///< per muscle: fibre length [m], velocity [m/s], force [N]
  VecX fAD, fTL, fFV;            ///< per muscle: the three factors
  VecX activeTorque;             ///< nv: Σ d F
  VecX passiveTorque;            ///< nv
  VecX torque;                   ///< nv: active + passive
  MatX dtau_dq, dtau_dv;         ///< nv × nv
  MatX dtau_dgamma;              ///< nv × nmuscles
  VecX dF_dl, dF_dv, dF_dgamma;  ///< scratch per muscle
  VecX armValue, armSlope;       ///< scratch: d and ∂d/∂q of one muscle's arms (most arms)
  /// Scratch of muscleTorqueWeightedHessian, over one muscle's variables (2 × most arms + 1).
  MatX localHessian, localJacobian;
  VecX localGradient, localArmsGradient;
};

/// Joint torques τ = τ_a + τ_p (dim nv) of the muscles at joint positions q, velocities v (dim nv)
/// and calcium concentrations gamma (dim nmuscles) into md.torque; with derivatives = true also
/// md.dtau_dq, md.dtau_dv (nv × nv) and md.dtau_dgamma (nv × nmuscles). No heap allocation.
void muscleTorques(const MuscleModel& mm, MuscleData& md, const Eigen::Ref<const VecX>& q,
                   const Eigen::Ref<const VecX>& v, const Eigen::Ref<const VecX>& gamma,
                   bool derivatives);

/// The Hessian of the weighted torque φ = λᵀ τ(q, v, γ) (τ as muscleTorques computes it: active
/// plus passive) with respect to y = [q; v; γ] (dim 2 nv + nmuscles), written into H (that size,
/// symmetric, both triangles). lambda: dim nv [1/(N·m) in the units of the caller's weights].
/// Exact, from the second derivatives of the Hill relations, the moment arms and the passive
/// torques; at the relations' kinks (v = 0, l = 1.1 l0, γ = 0, v = v_max) the one-sided value
/// the first derivatives use. No heap allocation (md from the same MuscleModel).
void muscleTorqueWeightedHessian(const MuscleModel& mm, MuscleData& md,
                                 const Eigen::Ref<const VecX>& q, const Eigen::Ref<const VecX>& v,
                                 const Eigen::Ref<const VecX>& gamma,
                                 const Eigen::Ref<const VecX>& lambda, Eigen::Ref<MatX> H);

/// Calcium dynamics γ̇ = b2 (b3 u − γ) (all dim nmuscles); ∂γ̇/∂γ = −b2 I, ∂γ̇/∂u = b2 b3 I.
inline void activationDynamics(const MuscleModel& mm, const Eigen::Ref<const VecX>& u,
                               const Eigen::Ref<const VecX>& gamma, Eigen::Ref<VecX> gammaDot) {
  gammaDot = mm.b2 * (mm.b3 * u - gamma);
}

}  // namespace colloco
