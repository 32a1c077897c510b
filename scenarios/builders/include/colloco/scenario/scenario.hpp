// A scenario file (YAML): the description of one optimal-motion task on one robot.
//
// loadScenario() reads and checks a file strictly: unknown keys, wrong types, unknown joint or
// muscle names, and infeasible bounds (min > max, a fixed boundary value outside the URDF's
// limits) are InputFileError with "FILE:LINE: key 'a.b': reason". The schema is documented in
// scenarios/builders/README.md. Sections that later stages own (`replay`, `validation`,
// `render`) are kept as opaque YAML maps for them to read.
#pragma once

#include <yaml-cpp/yaml.h>

#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "colloco/model/actuators.hpp"
#include "colloco/model/model.hpp"
#include "colloco/muscle/muscle.hpp"
#include "colloco/ocp/mirror.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::scenario {

/// A value that is either fixed (min == max) or bounded in [min, max] (±inf when open).
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool fixed() const { return min == max; }
};

/// Bounds on named quantities of the state x = [q; v; γ] and of the controls.
/// Keys are joint names (positions, velocities), muscle names (calcium) or control names
/// (controls: actuated joint names for torque-driven models, muscle names for muscle models).
struct StateRanges {
  std::map<std::string, Range> positions, velocities, calcium;
};

/// Where in the file a value came from, for errors found after parsing.
struct SourceMark {
  std::string file;
  int line = 0;
  std::string key;
  /// "FILE:LINE: key 'KEY': message".
  std::string message(const std::string& what) const;
};

enum class Scheme { HermiteSimpson, Trapezoidal };

/// The weights of the objective:  J = time·T + effort·∫uᵀu dt + tracking·∫Σ w_j (q_j − r_j)² dt
/// + velocity·∫vᵀv dt.
struct Objective {
  double time = 0.0;
  double effort = 0.0;
  double tracking = 0.0;
  double velocity = 0.0;  ///< adds velocity·∫vᵀv dt (a regularization)
  SourceMark mark;
};

/// Tracking of a measured joint trajectory (positions by joint name over time).
struct Tracking {
  std::string reference;                  ///< resolved path of the CSV or JSON file
  std::map<std::string, double> weights;  ///< per tracked joint; default 1 for every column
  double weight = 1.0;                    ///< scales all joint weights
  double effortWeight = 0.0;              ///< adds effortWeight·∫uᵀu dt
  bool durationFromReference = false;     ///< phase duration = reference time span
  // the loaded reference
  std::vector<double> time;                              ///< increasing, from the file
  std::map<std::string, std::vector<double>> positions;  ///< per joint, same length as time
  SourceMark mark;
};

/// Parses the text of a tracking reference `file` into `time` and `positions` (cleared first):
/// CSV ('#' comments, a header "time,<joint>,...", then rows of finite numbers), or JSON
/// {"time": [...], "positions": {"<joint>": [...]}} when `file` ends in ".json". Times increase,
/// every column has one value per time, at least two samples. Throws InputFileError
/// "FILE:LINE: reason".
void parseReference(const std::string& text, const std::string& file, std::vector<double>& time,
                    std::map<std::string, std::vector<double>>& positions);

/// A named contact frame of the model (`model.contacts`).
struct ContactSpec {
  enum class Type { Point, Flat };
  std::string frame;  ///< a frame of the model (a URDF link)
  Type type = Type::Point;
  double radius = 0.0;  ///< point: sphere radius [m]; the frame is the sphere's centre
  /// point: the sphere rolls on the ground (its bottom point at rest) instead of its centre being
  /// held (colloco/dynamics/contact.hpp)
  bool rolling = false;
  double length = 0.0, width = 0.0;  ///< flat: sole extent along the frame's x and y axes [m]
  SourceMark mark;
};

/// Per-phase contact constraints (`constraints:` at the top level, overridden per phase).
struct PhaseConstraints {
  std::optional<double> friction;           ///< μ of the linearized friction pyramid
  std::optional<double> minNormalForce;     ///< f_z ≥ this [N]
  std::optional<double> copMargin;          ///< flat contacts: CoP this far inside the edges [m]
  std::optional<double> torsionalFriction;  ///< flat contacts: |n_z| ≤ this · f_z [m]
  /// Swing contacts (declared, not active in the phase): z ≥ z0 + h(t), h = height sin(π t/T)
  /// − margin (1 − sin(π t/T)); z0 the sphere radius (points) or 0 (the four sole corners).
  std::optional<double> clearanceHeight, clearanceMargin;
  /// y(frames[0]) − y(frames[1]) ≥ lateralSeparation [m] at every grid point.
  std::vector<std::string> separationFrames;
  std::optional<double> lateralSeparation;
  SourceMark mark;
};

/// A linkage between the end of phase `from` and the start of phase `to` (`linkages:`):
///   x_to(0) = P x_from(T) − shift,
/// P the identity (periodic) or the left/right mirror map (mirror), shift on the joint positions
/// (dim nv, model order). Consecutive phases are always linked by continuity.
struct LinkageSpec {
  enum class Type { Periodic, Mirror };
  Type type = Type::Periodic;
  int from = 0, to = 0;       ///< phase indices
  std::vector<double> shift;  ///< dim nv
  SourceMark mark;
};

/// The generated guess of a contact motion (`guess:` keys besides trajectory and controls).
struct ContactGuessSpec {
  std::optional<double> baseHeight;    ///< base_z [m]; default: standing on the seed pose
  double sway = 0.0;                   ///< base_y swing toward the stance contacts [m]
  std::map<std::string, double> pose;  ///< seed joint angles; default: limit midpoints
};

struct ScenarioPhase {
  std::string name = "phase";
  std::vector<std::string> contacts;  ///< active contact frames (names of model.contacts)
  PhaseConstraints constraints;
  Range duration{1.0, 1.0};
  double durationGuess = 1.0;
  int gridPoints = 20;
  Scheme scheme = Scheme::HermiteSimpson;
  bool refine = false;            ///< mesh refinement requested
  double refineTolerance = 1e-6;  ///< max local error
  int refineMaxRounds = 4;        ///< solves including the first
  /// a control changing by more than this fraction of its range over an interval marks a switch,
  /// which is refined (MeshRefinementOptions::switchFraction; 0: not refined)
  double refineSwitchFraction = 0.25;
  StateRanges initial, final;  ///< boundary conditions
  StateRanges bounds;          ///< path-bound overrides (default: the URDF's limits)
  std::map<std::string, Range> controlBounds;  ///< control bound overrides by control name
  Objective objective;
  std::optional<Tracking> tracking;
  SourceMark mark;
};

struct Solver {
  /// Ipopt options as given (text); the type comes from Ipopt's registered options.
  std::map<std::string, std::string> ipopt;
  /// "limited_memory" (default: Ipopt's L-BFGS) or "jacobian_differences" (the transcription's
  /// Hessian of the Lagrangian by differences of the exact Jacobians). "exact" is rejected until
  /// the dynamics supply second derivatives.
  std::string hessian = "limited_memory";
  bool verbose = false;
  /// Wall-clock limit of the whole solve in seconds (solver.max_wall_time): the solve stops
  /// with status "max_wall_time" after the iteration that crosses it.
  double maxWallTime = 600.0;
};

struct Guess {
  std::string trajectory;  ///< resolved path of a solution.json / trajectory file, or empty
  std::map<std::string, double> controls;  ///< constant control guess by control name
  std::optional<double> allControls;       ///< constant control guess for every control
  SourceMark mark;
};

/// A parsed, checked scenario with its model loaded.
struct Scenario {
  std::string file;  ///< path of the scenario file as given
  std::string name;  ///< `name`, or the file's stem
  std::string description;
  std::string urdf;     ///< resolved path (relative to the scenario file's folder)
  std::string muscles;  ///< resolved path, empty if torque-driven
  bool floatingBase = false;
  std::map<std::string, double> lockedJoints;  ///< model.locked_joints (a reduced model)
  bool balanceInertia = false;                 ///< model.balance_inertia
  ActuatorMap actuators;                       ///< model.actuators, already applied to `model`
  std::shared_ptr<const Model> model;
  std::shared_ptr<const MuscleModel> muscleModel;  ///< null if torque-driven
  std::vector<ContactSpec> contacts;               ///< model.contacts
  std::optional<MirrorNaming> mirrorNaming;        ///< model.mirror (else detected when needed)
  std::optional<MirrorMap> mirror;    ///< derived from the kinematics for mirror linkages
  std::vector<ScenarioPhase> phases;  ///< in time order
  std::vector<LinkageSpec> linkages;
  ContactGuessSpec contactGuess;
  Solver solver;
  Guess guess;
  /// Sections owned by later stages, stored as read (null node when absent).
  YAML::Node replay, validation, render, robustness;

  int nv() const { return model->nv; }
  int nm() const { return muscleModel ? muscleModel->size() : 0; }
  /// The declared contact named `frame`, or null.
  const ContactSpec* contact(const std::string& frame) const;
};

/// Reads and checks `path`; loads the URDF and the muscle file. Throws InputFileError.
Scenario loadScenario(const std::string& path);

/// Parses a scenario from text; relative paths are resolved against `directory`.
Scenario parseScenario(const std::string& text, const std::string& file,
                       const std::string& directory);

}  // namespace colloco::scenario
