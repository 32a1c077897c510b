#include "colloco/mujoco/solution_replay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <system_error>

#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/util/file_io.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace colloco::mj {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

int findName(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  return it == names.end() ? -1 : static_cast<int>(it - names.begin());
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

json number(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

// The phase of `trajectory` containing t and its state / control, into preallocated buffers.
struct PhaseCursor {
  const Trajectory* trajectory = nullptr;
  int phase(double t) const {
    const int p = trajectory->phaseAt(t);
    return std::clamp(p, 0, static_cast<int>(trajectory->phases.size()) - 1);
  }
};

}  // namespace

TrajectoryLayout trajectoryLayout(const Model& model, const MuscleModel* muscles,
                                  const TrajectoryPhase& ph) {
  const int nv = model.nv, nm = muscles ? muscles->size() : 0;
  const std::string where = "trajectory phase '" + ph.name + "'";
  TrajectoryLayout L;
  if (ph.nx() != 2 * nv + nm)
    throw SolutionError(where + " has " + std::to_string(ph.nx()) + " states, the model needs " +
                        std::to_string(2 * nv + nm) + " (" + std::to_string(nv) + " joints" +
                        (nm ? ", " + std::to_string(nm) + " muscles" : std::string()) + ")");
  const bool named = !ph.stateNames.empty();
  if (named && static_cast<int>(ph.stateNames.size()) != ph.nx())
    throw SolutionError(where + ": state_names has the wrong length");
  const auto stateRow = [&](const std::string& name, int fallback) {
    if (!named) return fallback;
    const int r = findName(ph.stateNames, name);
    if (r < 0)
      throw SolutionError(where + " has no state '" + name +
                          "' (its states: " + joined(ph.stateNames) + ")");
    return r;
  };
  for (int i = 0; i < nv; ++i) {
    L.q.push_back(stateRow(model.jointName[i], i));
    L.v.push_back(stateRow(model.jointName[i] + "_velocity", nv + i));
  }
  for (int m = 0; m < nm; ++m)
    L.gamma.push_back(stateRow(muscles->muscles[m].name + "_calcium", 2 * nv + m));

  const bool cnamed = !ph.controlNames.empty();
  if (cnamed && static_cast<int>(ph.controlNames.size()) != ph.nu())
    throw SolutionError(where + ": control_names has the wrong length");
  if (muscles) {
    if (ph.nu() != nm)
      throw SolutionError(where + " has " + std::to_string(ph.nu()) +
                          " controls, the muscle model has " + std::to_string(nm) + " muscles");
    for (int m = 0; m < nm; ++m) {
      int r = m;
      if (cnamed) {
        r = findName(ph.controlNames, muscles->muscles[m].name + "_excitation");
        if (r < 0) r = findName(ph.controlNames, muscles->muscles[m].name);
        if (r < 0)
          throw SolutionError(where + " has no control for muscle '" + muscles->muscles[m].name +
                              "' (its controls: " + joined(ph.controlNames) + ")");
      }
      L.excitation.push_back(r);
    }
  } else {
    std::vector<int> actuated;
    for (int i = 0; i < nv; ++i)
      if (model.actuated[i]) actuated.push_back(i);
    if (ph.nu() != static_cast<int>(actuated.size()))
      throw SolutionError(where + " has " + std::to_string(ph.nu()) + " controls, the model has " +
                          std::to_string(actuated.size()) + " actuated joints");
    L.controlJoint.assign(ph.nu(), -1);
    for (int c = 0; c < ph.nu(); ++c) {
      int j = actuated[c];
      if (cnamed) {
        std::string n = ph.controlNames[c];
        const std::string suffix = "_effort";
        if (n.size() > suffix.size() &&
            n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0)
          n.resize(n.size() - suffix.size());
        j = model.jointIndex(n);
        if (j < 0 || !model.actuated[j])
          throw SolutionError(where + ": control '" + ph.controlNames[c] +
                              "' is not an actuated joint of the model");
      }
      L.controlJoint[c] = j;
    }
  }
  return L;
}

Reference trajectoryReference(std::shared_ptr<const Model> model, const Trajectory& trajectory,
                              std::shared_ptr<const MuscleModel> muscles,
                              MuscleFeedforward feedforward) {
  if (trajectory.phases.empty()) throw SolutionError("the trajectory has no phases");
  struct State {
    std::shared_ptr<const Model> model;
    std::shared_ptr<const MuscleModel> muscles;
    Trajectory trajectory;
    std::vector<TrajectoryLayout> layouts;
    MuscleFeedforward feedforward;
    std::unique_ptr<MuscleData> md;
    VecX x, u, gamma;
  };
  auto s = std::make_shared<State>();
  s->model = std::move(model);
  s->muscles = std::move(muscles);
  s->trajectory = trajectory;
  s->feedforward = feedforward;
  int maxX = 0, maxU = 0;
  for (const auto& ph : s->trajectory.phases) {
    s->layouts.push_back(trajectoryLayout(*s->model, s->muscles.get(), ph));
    maxX = std::max(maxX, ph.nx());
    maxU = std::max(maxU, ph.nu());
  }
  s->x.resize(maxX);
  s->u.resize(maxU);
  if (s->muscles) {
    s->md = std::make_unique<MuscleData>(*s->muscles);
    s->gamma.resize(s->muscles->size());
  }
  return [s](double t, VecX& q, VecX& v, VecX& uff) {
    const int nv = s->model->nv;
    q.resize(nv);
    v.resize(nv);
    uff.resize(nv);
    const int p = PhaseCursor{&s->trajectory}.phase(t);
    const TrajectoryPhase& ph = s->trajectory.phases[p];
    const TrajectoryLayout& L = s->layouts[p];
    auto x = s->x.head(ph.nx());
    ph.state(t, x);
    for (int i = 0; i < nv; ++i) {
      q[i] = x[L.q[i]];
      v[i] = x[L.v[i]];
    }
    uff.setZero();
    if (!s->muscles) {
      auto u = s->u.head(ph.nu());
      ph.control(t, u);
      for (int c = 0; c < ph.nu(); ++c) uff[L.controlJoint[c]] = u[c];
    } else if (s->feedforward == MuscleFeedforward::PlannedTorque) {
      for (int m = 0; m < s->muscles->size(); ++m) s->gamma[m] = x[L.gamma[m]];
      muscleTorques(*s->muscles, *s->md, q, v, s->gamma, false);
      uff = s->md->torque;
    }
  };
}

MuscleActuator::MuscleActuator(std::shared_ptr<const Model> model,
                               std::shared_ptr<const MuscleModel> muscles,
                               const Trajectory& trajectory)
    : model_(std::move(model)),
      muscles_(std::move(muscles)),
      trajectory_(trajectory),
      md_(*muscles_) {
  if (trajectory_.phases.empty()) throw SolutionError("the trajectory has no phases");
  int maxX = 0, maxU = 0;
  for (const auto& ph : trajectory_.phases) {
    layouts_.push_back(trajectoryLayout(*model_, muscles_.get(), ph));
    maxX = std::max(maxX, ph.nx());
    maxU = std::max(maxU, ph.nu());
  }
  const int nm = muscles_->size();
  gamma_ = VecX::Zero(nm);
  u0_ = VecX::Zero(nm);
  u1_ = VecX::Zero(nm);
  x_ = VecX::Zero(maxX);
  uPhase_ = VecX::Zero(maxU);
}

void MuscleActuator::excitation(double t, VecX& u) {
  const int p = PhaseCursor{&trajectory_}.phase(t);
  const TrajectoryPhase& ph = trajectory_.phases[p];
  auto up = uPhase_.head(ph.nu());
  ph.control(t, up);
  for (int m = 0; m < muscles_->size(); ++m)
    u[m] = std::clamp(up[layouts_[p].excitation[m]], 0.0, 1.0);
}

void MuscleActuator::reset(double t0, const VecX&, const VecX&) {
  const int p = PhaseCursor{&trajectory_}.phase(t0);
  const TrajectoryPhase& ph = trajectory_.phases[p];
  auto x = x_.head(ph.nx());
  ph.state(t0, x);
  for (int m = 0; m < muscles_->size(); ++m) gamma_[m] = x[layouts_[p].gamma[m]];
  maxGammaDev_ = 0.0;
}

void MuscleActuator::activations(VecX& a) const {
  a.resize(muscles_->size());
  for (int m = 0; m < muscles_->size(); ++m) a[m] = activationFactor(gamma_[m], muscles_->b1);
}

void MuscleActuator::step(double t, double dt, const VecX& q, const VecX& v, VecX& tau) {
  muscleTorques(*muscles_, md_, q, v, gamma_, false);
  tau = md_.torque;
  // exact calcium update for u linear over [t, t + dt]
  excitation(t, u0_);
  excitation(t + dt, u1_);
  const double b2 = muscles_->b2, b3 = muscles_->b3, decay = std::exp(-b2 * dt);
  for (int m = 0; m < muscles_->size(); ++m) {
    const double slope = (u1_[m] - u0_[m]) / dt;
    const double p0 = b3 * (u0_[m] - slope / b2), p1 = b3 * (u1_[m] - slope / b2);
    gamma_[m] = p1 + (gamma_[m] - p0) * decay;
  }
  const int p = PhaseCursor{&trajectory_}.phase(t + dt);
  const TrajectoryPhase& ph = trajectory_.phases[p];
  auto x = x_.head(ph.nx());
  ph.state(t + dt, x);
  for (int m = 0; m < muscles_->size(); ++m)
    maxGammaDev_ = std::max(maxGammaDev_, std::abs(gamma_[m] - x[layouts_[p].gamma[m]]));
}

// ---- solution files ------------------------------------------------------------------------

namespace {

/// A path read from the solution file `solutionFile`: relative ones are relative to its folder
/// (the rule colloco uses when writing solution files), absolute ones are kept.
std::string pathFromSolution(const std::string& solutionFile, const std::string& stored) {
  if (stored.empty() || fs::path(stored).is_absolute()) return stored;
  const fs::path joined = fs::path(solutionFile).parent_path() / stored;
  // the lexically normal form only when it names the same file (after a symbolic link in the
  // folder's path, "link/.." is the link target's parent)
  const fs::path tidy = joined.lexically_normal();
  std::error_code ec;
  const bool same = fs::equivalent(joined, tidy, ec) && !ec;
  return (same ? tidy : joined).generic_string();
}

}  // namespace

SolutionDocument loadSolutionFile(const std::string& path) {
  std::string text;
  const std::string error = readWholeFile(path, text);
  if (!error.empty()) throw SolutionError(path + ": cannot read the solution file: " + error);
  return parseSolutionDocument(text, path);
}

SolutionDocument parseSolutionDocument(const std::string& text, const std::string& path) {
  SolutionDocument s;
  s.file = path;
  try {
    s.doc = json::parse(text);
  } catch (const json::exception& e) {
    throw SolutionError(path + ": not a JSON document: " + e.what());
  }
  if (!s.doc.is_object() || !s.doc.contains("trajectory"))
    throw SolutionError(path + ": not a solution file (expected an object with \"trajectory\")");
  try {
    s.trajectory = Trajectory::fromJson(s.doc.at("trajectory"));
  } catch (const std::exception& e) {
    throw SolutionError(path + ": trajectory: " + e.what());
  }
  try {
    if (s.doc.contains("scenario") && s.doc["scenario"].is_object() &&
        s.doc["scenario"].contains("file"))
      s.scenarioFile = pathFromSolution(path, s.doc["scenario"]["file"].get<std::string>());
    if (s.doc.contains("model")) {
      const json& m = s.doc.at("model");
      if (!m.is_object()) throw SolutionError(path + ": \"model\" must be an object");
      if (m.contains("urdf")) s.urdf = pathFromSolution(path, m["urdf"].get<std::string>());
      if (m.contains("muscles_file"))
        s.musclesFile = pathFromSolution(path, m["muscles_file"].get<std::string>());
      if (m.contains("floating_base")) s.floatingBase = m["floating_base"].get<bool>();
      if (m.contains("locked_joints"))
        s.lockedJoints = m["locked_joints"].get<std::map<std::string, double>>();
      if (m.contains("balance_inertia")) s.balanceInertia = m["balance_inertia"].get<bool>();
      if (m.contains("joints")) s.joints = m["joints"].get<std::vector<std::string>>();
      if (m.contains("actuators")) {
        std::map<std::string, std::map<std::string, double>> values;
        std::map<std::string, std::string> types;
        for (const auto& [joint, drive] : m.at("actuators").items()) {
          for (const auto& [key, x] : drive.items()) {
            if (key == "type")
              types[joint] = x.get<std::string>();
            else
              values[joint][key] = x.get<double>();
          }
        }
        try {
          s.actuators = actuatorsFromValues(values, types);
        } catch (const std::invalid_argument& e) {
          throw SolutionError(path + ": model.actuators: " + e.what());
        }
      }
      if (m.contains("control_limits")) {
        for (const auto& [joint, pair] : m.at("control_limits").items()) {
          if (!pair.is_array() || pair.size() != 2)
            throw SolutionError(path + ": model.control_limits." + joint +
                                ": expected [lower, upper]");
          const auto side = [](const json& x, double open) {
            return x.is_null() ? open : x.get<double>();
          };
          s.controlLimits[joint] = {side(pair[0], -HUGE_VAL), side(pair[1], HUGE_VAL)};
        }
      }
    }
    if (s.doc.contains("plan_checks") && !s.doc.at("plan_checks").is_null()) {
      // the values the replay's report copies (number or null): checked here, before any replay
      const json& pc = s.doc.at("plan_checks");
      const auto value = [&](const char* group, const char* key) {
        const json* x = &pc;
        for (const char* k : {group, key}) {
          if (!k) continue;
          if (!x->is_object() || !x->contains(k))
            throw SolutionError(path + ": plan_checks: missing \"" + std::string(k) + "\"");
          x = &x->at(k);
        }
        if (!x->is_number() && !x->is_null())
          throw SolutionError(path + ": plan_checks." + (group ? std::string(group) + "." : "") +
                              key + ": expected a number or null");
      };
      value("state_bounds", "violated_fraction");
      value(nullptr, "path_violated_fraction");
      value("reintegration", "position_drift_max");
      s.planChecks = pc;
    }
    if (s.doc.contains("contact_model")) {
      s.planFriction = s.doc.at("contact_model").at("friction").get<double>();
      if (!(s.planFriction > 0.0) || !std::isfinite(s.planFriction))
        throw SolutionError(path + ": contact_model.friction must be a number > 0");
    }
    if (s.doc.contains("contact_forces")) {
      const json& cf = s.doc.at("contact_forces");
      if (!cf.is_array() || cf.size() != s.trajectory.phases.size())
        throw SolutionError(path + ": \"contact_forces\" must have one entry per trajectory phase");
      for (size_t p = 0; p < cf.size(); ++p) {
        std::map<std::string, std::vector<Vec3>> phase, cops;
        const size_t n = s.trajectory.phases[p].times.size();
        // entry[key]: one finite 3-vector per grid point
        const auto points = [&](const std::string& contact, const json& entry, const char* key) {
          std::vector<Vec3> out;
          for (const auto& f : entry.at(key)) {
            const auto a = f.get<std::vector<double>>();
            if (a.size() != 3 || !std::isfinite(a[0] + a[1] + a[2]))
              throw SolutionError(path + ": contact_forces." + contact + "." + key +
                                  ": expected finite [x, y, z]");
            out.emplace_back(a[0], a[1], a[2]);
          }
          if (out.size() != n)
            throw SolutionError(path + ": contact_forces." + contact + "." + key +
                                ": one entry per grid point expected");
          return out;
        };
        for (const auto& [contact, entry] : cf[p].at("contacts").items()) {
          phase[contact] = points(contact, entry, "force");
          if (entry.contains("cop")) cops[contact] = points(contact, entry, "cop");
        }
        s.planForces.push_back(std::move(phase));
        s.planCops.push_back(std::move(cops));
      }
    }
  } catch (const json::exception& e) {
    throw SolutionError(path + ": model or scenario information: " + e.what());
  }
  return s;
}

SolutionReplayInput inputFromSolution(const SolutionDocument& sol) {
  SolutionReplayInput in;
  in.name = sol.doc.contains("scenario") && sol.doc["scenario"].is_object()
                ? sol.doc["scenario"].value("name", fs::path(sol.file).stem().string())
                : fs::path(sol.file).stem().string();
  in.trajectory = sol.trajectory;
  in.solutionJoints = sol.joints;
  if (sol.urdf.empty())
    throw SolutionError(sol.file +
                        ": the solution names no model (\"model.urdf\"); give --scenario");
  std::error_code urdfError;
  if (!fs::is_regular_file(sol.urdf, urdfError))
    throw SolutionError(sol.file + ": model.urdf '" + sol.urdf + "' not found; give --scenario");
  try {
    UrdfOptions uo;
    uo.floatingBase = sol.floatingBase;
    uo.lockedJoints = sol.lockedJoints;
    uo.balanceInertia = sol.balanceInertia;
    Model loaded = loadUrdf(sol.urdf, uo);
    applyActuators(loaded, sol.actuators);
    auto model = std::make_shared<const Model>(std::move(loaded));
    in.model = model;
    in.urdfOptions = uo;
    in.actuators = sol.actuators;
    in.controlLimits = sol.controlLimits;
    in.planForces = sol.planForces;
    in.planCops = sol.planCops;
    in.planFriction = sol.planFriction;
    in.planChecks = sol.planChecks;
    if (!sol.musclesFile.empty())
      in.muscles = std::make_shared<const MuscleModel>(loadMuscles(sol.musclesFile, *model));
  } catch (const std::exception& e) {
    throw SolutionError(sol.file + ": cannot load its model: " + e.what());
  }
  return in;
}

// ---- the replay map --------------------------------------------------------------------------

ReplaySetup replaySetup(const SolutionReplayInput& input, const SolutionReplayOptions& options) {
  const Model& model = *input.model;
  const int nv = model.nv;
  ReplaySetup s;
  s.mjcf.integrator = Integrator::RK4;
  s.replay.openLoop = options.openLoop;
  s.shift = VecX::Zero(nv);
  // default feet: every contact frame of the plan
  std::vector<std::string> feet;
  for (const auto& ph : input.trajectory.phases)
    for (const auto& c : ph.contacts)
      if (findName(feet, c) < 0) feet.push_back(c);
  double footRadius = 0.02;
  bool footBoxes = false;  // replay.foot_boxes: box geoms at the feet instead of spheres
  ContactBox footBox;
  std::string gainsMode = "default";
  VecX kp = VecX::Constant(nv, s.replay.kpDefault), kd = VecX::Constant(nv, s.replay.kdDefault);
  double frequency = 0, damping = 1;

  if (input.replay && !input.replay.IsNull()) {
    const YamlNode r(input.replay, input.configFile, "replay");
    r.expectKeys({"timestep",    "integrator",        "control_rate",
                  "gains",       "saturate",          "muscles",
                  "cycles",      "periodic",          "feet",
                  "foot_radius", "foot_boxes",        "fall_height",
                  "contact",     "compare_open_loop", "servo",
                  "latency",     "command_latency",   "sensor_noise",
                  "model",       "muscle_strength",   "ball"});
    s.replay.servo = r.boolean("servo", true);
    s.replay.latency = r.number("latency", 0.0);
    if (!(s.replay.latency >= 0.0) || !std::isfinite(s.replay.latency))
      r.at("latency").fail("expected a finite number >= 0 [s]");
    s.replay.commandLatency = r.number("command_latency", 0.0);
    if (!(s.replay.commandLatency >= 0.0) || !std::isfinite(s.replay.commandLatency))
      r.at("command_latency").fail("expected a finite number >= 0 [s]");
    if (r.has("sensor_noise")) {
      const YamlNode n = r.at("sensor_noise");
      n.expectKeys({"position", "velocity", "seed"});
      s.replay.positionNoise = n.number("position", 0.0);
      s.replay.velocityNoise = n.number("velocity", 0.0);
      if (!(s.replay.positionNoise >= 0.0) || !(s.replay.velocityNoise >= 0.0) ||
          !std::isfinite(s.replay.positionNoise + s.replay.velocityNoise))
        n.fail("position and velocity noise must be finite and >= 0");
      const int seed = n.integer("seed", 1);
      if (seed < 0) n.at("seed").fail("expected an integer >= 0");
      s.replay.seed = static_cast<unsigned>(seed);
    }
    if (r.has("model")) {
      fs::path file(r.string("model"));
      if (file.is_relative()) file = fs::path(input.configFile).parent_path() / file;
      if (!fs::is_regular_file(file))
        r.at("model").fail("model file '" + file.string() + "' not found");
      s.plantUrdf = file.string();
    }
    s.muscleStrength = r.number("muscle_strength", 1.0);
    if (!(s.muscleStrength > 0.0) || !std::isfinite(s.muscleStrength))
      r.at("muscle_strength").fail("expected a finite number > 0");
    if (r.has("muscle_strength") && !input.muscles)
      r.at("muscle_strength").fail("the model has no muscles");
    s.mjcf.timestep = r.number("timestep", s.mjcf.timestep);
    if (!(s.mjcf.timestep > 0)) r.at("timestep").fail("must be > 0");
    if (r.has("integrator")) {
      const std::string i = r.string("integrator");
      if (i == "euler")
        s.mjcf.integrator = Integrator::Euler;
      else if (i == "rk4")
        s.mjcf.integrator = Integrator::RK4;
      else if (i == "implicit")
        s.mjcf.integrator = Integrator::Implicit;
      else
        r.at("integrator").fail("expected euler, rk4 or implicit");
    }
    s.replay.controlRate = r.number("control_rate", 1.0 / s.mjcf.timestep);
    if (!(s.replay.controlRate > 0)) r.at("control_rate").fail("must be > 0");
    s.replay.saturate = r.boolean("saturate", true);
    if (r.has("muscles")) {
      const std::string m = r.string("muscles");
      if (m != "in_loop" && m != "torque") r.at("muscles").fail("expected in_loop or torque");
      s.musclesInLoop = m == "in_loop";
    }
    s.cycles = r.integer("cycles", 1);
    if (s.cycles < 1) r.at("cycles").fail("must be >= 1");
    if (r.has("gains")) {
      const YamlNode g = r.at("gains");
      g.expectKeys({"kp", "kd", "frequency", "damping_ratio"});
      if (g.has("frequency")) {
        gainsMode = "mass_scaled";
        frequency = g.number("frequency");
        damping = g.number("damping_ratio", 1.0);
        if (!(frequency > 0) || !(damping >= 0))
          g.fail("frequency must be > 0, damping_ratio >= 0");
        if (g.has("kp") || g.has("kd")) g.fail("give either kp/kd or frequency/damping_ratio");
      }
      const auto read = [&](const char* key, VecX& out) {
        if (!g.has(key)) return;
        gainsMode = "given";
        const YamlNode k = g.at(key);
        if (k.isScalar()) {
          out.setConstant(k.asNumber());
        } else {
          for (const auto& joint : k.keys()) {
            const int j = model.jointIndex(joint);
            if (j < 0) k.at(joint).fail("unknown joint '" + joint + "'");
            out[j] = k.number(joint);
          }
        }
        if ((out.array() < 0).any() || !out.allFinite()) k.fail("gains must be finite and >= 0");
      };
      read("kp", kp);
      read("kd", kd);
    }
    if (r.has("periodic")) {
      const YamlNode p = r.at("periodic");
      p.expectKeys({"period", "shift"});
      s.period = p.number("period");
      if (!(s.period > 0)) p.at("period").fail("must be > 0");
      if (p.has("shift")) {
        const YamlNode sh = p.at("shift");
        for (const auto& joint : sh.keys()) {
          const int j = model.jointIndex(joint);
          if (j < 0) sh.at(joint).fail("unknown joint '" + joint + "'");
          s.shift[j] = sh.number(joint);
        }
      }
    }
    if (r.has("feet")) {
      feet.clear();
      for (const YamlNode& f : r.at("feet").elements()) {
        const std::string name = f.asString();
        if (model.frameIndex(name) < 0) f.fail("unknown frame '" + name + "'");
        feet.push_back(name);
      }
    }
    footRadius = r.number("foot_radius", footRadius);
    if (!(footRadius > 0)) r.at("foot_radius").fail("must be > 0");
    if (r.has("foot_boxes")) {
      const YamlNode b = r.at("foot_boxes");
      b.expectKeys({"half_size", "offset"});
      const std::vector<double> h = b.at("half_size").asNumbers();
      if (h.size() != 3 || !(std::min({h[0], h[1], h[2]}) > 0) ||
          !std::isfinite(h[0] + h[1] + h[2]))
        b.at("half_size").fail("expected 3 positive numbers [m]");
      footBoxes = true;
      footBox.halfSize = Vec3(h[0], h[1], h[2]);
      footBox.placement.p = Vec3(0.0, 0.0, h[2]);  // bottom face on the frame's x-y plane
      if (b.has("offset")) {
        const std::vector<double> o = b.at("offset").asNumbers();
        if (o.size() != 3 || !std::isfinite(o[0] + o[1] + o[2]))
          b.at("offset").fail("expected 3 numbers [m]");
        footBox.placement.p = Vec3(o[0], o[1], o[2]);
      }
    }
    s.replay.fallHeight = r.number("fall_height", s.replay.fallHeight);
    if (r.has("contact")) {
      const YamlNode c = r.at("contact");
      c.expectKeys({"friction", "solref", "solimp", "noslip_iterations"});
      s.mjcf.noslipIterations = c.integer("noslip_iterations", 0);
      if (s.mjcf.noslipIterations < 0 || s.mjcf.noslipIterations > 1000)
        c.at("noslip_iterations").fail("expected 0..1000");
      const auto vec = [&](const char* key, auto& out, size_t n) {
        if (!c.has(key)) return;
        const std::vector<double> x = c.at(key).asNumbers();
        if (x.size() != n) c.at(key).fail("expected " + std::to_string(n) + " numbers");
        for (size_t i = 0; i < n; ++i) out[static_cast<int>(i)] = x[i];
      };
      vec("friction", s.mjcf.friction, 3);
      vec("solref", s.mjcf.solref, 2);
      vec("solimp", s.mjcf.solimp, 5);
    }
    s.compareOpenLoop = r.boolean("compare_open_loop", true);
    if (r.has("ball")) {
      const YamlNode b = r.at("ball");
      b.expectKeys({"striker", "radius", "mass", "follow_through", "gap", "solref"});
      BallSpec spec;
      spec.striker = b.string("striker");
      if (model.frameIndex(spec.striker) < 0)
        b.at("striker").fail("unknown frame '" + spec.striker + "' in model " + model.name);
      spec.radius = b.number("radius", spec.radius);
      if (!(spec.radius > 0) || !std::isfinite(spec.radius))
        b.at("radius").fail("expected a radius > 0 [m]");
      spec.mass = b.number("mass", spec.mass);
      if (!(spec.mass > 0) || !std::isfinite(spec.mass))
        b.at("mass").fail("expected a mass > 0 [kg]");
      spec.followThrough = b.number("follow_through", spec.followThrough);
      if (!(spec.followThrough > 0) || !(spec.followThrough <= 1.0))
        b.at("follow_through").fail("expected a time in (0, 1] [s]");
      spec.gap = b.number("gap", spec.gap);
      if (!(spec.gap >= 0) || !(spec.gap < spec.radius))
        b.at("gap").fail("expected a distance in [0, radius) [m]");
      if (b.has("solref")) {
        const std::vector<double> x = b.at("solref").asNumbers();
        if (x.size() != 2 || !(x[0] > 0) || !(x[1] > 0) || !std::isfinite(x[0] + x[1]))
          b.at("solref").fail("expected two positive numbers: time constant [s], damping ratio");
        spec.solref = Eigen::Vector2d(x[0], x[1]);
      }
      s.ball = spec;
      s.ballKey = b.path();
    }
  } else {
    s.replay.controlRate = 1.0 / s.mjcf.timestep;
  }
  if (options.cycles > 0) s.cycles = options.cycles;
  for (const auto& f : feet) {
    if (model.frameIndex(f) < 0)
      throw SolutionError("the plan's contact '" + f + "' is not a frame of the model");
    if (footBoxes) {
      ContactBox box = footBox;
      box.frame = f;
      s.mjcf.contactBoxes.push_back(box);
    } else {
      s.mjcf.contactSpheres.push_back({f, footRadius});
    }
  }
  s.replay.footGeoms = feet;
  if (gainsMode == "mass_scaled") {
    Data data(model);
    VecX q0(nv), v0(nv), u0(nv);
    trajectoryReference(input.model, input.trajectory, input.muscles)(input.trajectory.startTime(),
                                                                      q0, v0, u0);
    const VecX Mii = crba(model, data, q0).diagonal();
    kp = frequency * frequency * Mii;
    kd = 2.0 * damping * frequency * Mii;
  }
  s.replay.kp = kp;
  s.replay.kd = kd;
  return s;
}

// ---- the replay and its report ---------------------------------------------------------------

namespace {

json metricsJson(const Model& model, const ReplayMetrics& met, bool periodicOrContacts) {
  json r;
  r["joint_rms_rad"] = number(met.jointRms);
  r["joint_max_rad"] = number(met.jointMax);
  r["fell"] = met.fell;
  r["fell_at_s"] = met.fell ? json(met.fellAt) : json(nullptr);
  r["cycles"] = met.cycles;
  r["base_position_rms_m"] = met.hasBase ? number(met.basePositionRms) : json(nullptr);
  r["base_position_max_m"] = met.hasBase ? number(met.basePositionMax) : json(nullptr);
  r["base_orientation_rms_rad"] = met.hasBase ? number(met.baseOrientationRms) : json(nullptr);
  r["base_orientation_max_rad"] = met.hasBase ? number(met.baseOrientationMax) : json(nullptr);
  r["plan_forward_speed_mps"] = met.hasBase ? number(met.planForwardSpeed) : json(nullptr);
  r["sim_forward_speed_mps"] = met.hasBase ? number(met.simForwardSpeed) : json(nullptr);
  r["forward_speed_error"] =
      met.hasBase && periodicOrContacts ? number(met.forwardSpeedError) : json(nullptr);
  r["forward_speed_error_relative"] =
      met.hasBase && periodicOrContacts && met.planForwardSpeed != 0.0
          ? number(std::abs(met.forwardSpeedError) / std::abs(met.planForwardSpeed))
          : json(nullptr);
  r["contact_agreement"] =
      met.hasContactSchedule && !met.feet.empty() ? number(met.contactAgreement) : json(nullptr);
  r["foot_slip_max_m"] = met.feet.empty() ? json(nullptr) : number(met.footSlipMax);
  r["feedback_ratio"] = number(met.feedbackRatio);
  r["feedback_torque_rms"] = number(met.feedbackTorqueRms);
  r["controller_torque_rms"] = number(met.controllerTorqueRms);
  r["saturated_fraction"] = met.saturatedFraction;
  r["feedforward_beyond_drive_fraction"] = met.feedforwardOutsideFraction;
  r["samples"] = met.samples;
  json joints = json::array();
  for (const auto& j : met.joints) {
    const int i = model.jointIndex(j.joint);
    joints.push_back({{"name", j.joint},
                      {"rms", number(j.rms)},
                      {"max", number(j.max)},
                      {"unit", model.jointType[i] == JointType::Prismatic ? "m" : "rad"}});
  }
  r["joints"] = joints;
  json feet = json::array();
  for (const auto& f : met.feet)
    feet.push_back({{"geom", f.geom},
                    {"agreement", met.hasContactSchedule ? number(f.agreement) : json(nullptr)},
                    {"slip_m", number(f.slip)},
                    {"stance_fraction", f.stanceFraction},
                    {"planned_stance_fraction",
                     met.hasContactSchedule ? json(f.plannedFraction) : json(nullptr)}});
  r["feet"] = feet;
  return r;
}

std::string timeseriesCsv(const Model& model, const ReplayOptions& opt, const ReplayResult& res,
                          bool actuatorModel) {
  std::ostringstream o;
  o << std::setprecision(10);
  o << "t";
  std::vector<int> act;
  for (int i = 0; i < model.nv; ++i) {
    const std::string& n = model.jointName[i];
    o << ',' << n << "_plan," << n << "_sim," << n << "_velocity_plan," << n << "_velocity_sim";
    if (model.actuated[i]) {
      o << ',' << n << "_tau_ff," << n << "_tau";
      if (actuatorModel) o << ',' << n << "_tau_actuator";
    }
  }
  for (const auto& f : opt.footGeoms)
    o << ',' << f << "_contact," << f << "_planned," << f << "_force_x," << f << "_force_y," << f
      << "_force_z";
  o << '\n';
  for (const auto& s : res.samples) {
    o << s.t;
    for (int i = 0; i < model.nv; ++i) {
      o << ',' << s.qPlan[i] << ',' << s.q[i] << ',' << s.vPlan[i] << ',' << s.v[i];
      if (model.actuated[i]) {
        o << ',' << s.tauFeedforward[i] << ',' << s.tauApplied[i];
        if (actuatorModel) o << ',' << s.tauActuatorModel[i];
      }
    }
    for (size_t f = 0; f < s.footContact.size(); ++f)
      o << ',' << int(s.footContact[f]) << ',' << int(s.footPlanned[f]) << ',' << s.footForce[f].x()
        << ',' << s.footForce[f].y() << ',' << s.footForce[f].z();
    o << '\n';
  }
  return o.str();
}

// The plan's force on foot `contact` at time t (plannedContactForce). Periodic plans: t is taken
// within the cycle.
Vec3 plannedForce(const SolutionReplayInput& input, const std::string& contact, double t) {
  return plannedContactForce(input.trajectory, input.planForces, contact, t);
}

// Contact forces, plan against MuJoCo, over the control samples (see replaySolution's header).
void contactForceMetrics(const SolutionReplayInput& input, const ReplayOptions& ro,
                         const ReplayResult& res, double period, double friction, json& r) {
  const std::vector<std::string>& feet = ro.footGeoms;
  const char* keys[] = {
      "normal_force_rms_error_bw", "support_force_ratio", "impact_peak_bw", "friction_use_max_sim",
      "friction_use_max_plan",     "plan_friction",       "sim_friction",   "friction_ratio"};
  for (const char* k : keys) r[k] = nullptr;
  r["contact_forces"] = json::array();
  if (feet.empty() || input.planForces.empty() || res.samples.empty()) return;
  const double weight = input.model->totalMass() * input.model->gravity.norm();
  const double t0 = input.trajectory.startTime();
  const double loaded = 0.05 * weight / static_cast<double>(feet.size());  // a foot bears load
  double errSq = 0, simSum = 0, planSum = 0, peak = 0, useSim = 0, usePlan = 0;
  std::vector<double> footErrSq(feet.size(), 0.0), footPeak(feet.size(), 0.0);
  for (const ReplaySample& smp : res.samples) {
    const double tc = period > 0 ? t0 + std::fmod(std::max(0.0, smp.t - t0), period) : smp.t;
    for (size_t f = 0; f < feet.size(); ++f) {
      const Vec3 fp = plannedForce(input, feet[f], tc);
      const Vec3& fs = smp.footForce[f];
      const double e = fs.z() - fp.z();
      errSq += e * e;
      footErrSq[f] += e * e;
      simSum += fs.z();
      planSum += fp.z();
      peak = std::max(peak, fs.z());
      footPeak[f] = std::max(footPeak[f], fs.z());
      if (fs.z() > loaded) useSim = std::max(useSim, fs.head<2>().norm() / (friction * fs.z()));
      if (fp.z() > loaded) usePlan = std::max(usePlan, fp.head<2>().norm() / (friction * fp.z()));
    }
  }
  const double n = static_cast<double>(res.samples.size());
  r["normal_force_rms_error_bw"] = number(std::sqrt(errSq / (n * feet.size())) / weight);
  r["support_force_ratio"] = planSum > 0 ? number(simSum / planSum) : json(nullptr);
  r["impact_peak_bw"] = number(peak / weight);
  r["friction_use_max_sim"] = number(useSim);
  r["friction_use_max_plan"] = number(usePlan);
  r["plan_friction"] = input.planFriction > 0 ? json(input.planFriction) : json(nullptr);
  r["sim_friction"] = friction;
  r["friction_ratio"] =
      input.planFriction > 0 ? number(friction / input.planFriction) : json(nullptr);
  for (size_t f = 0; f < feet.size(); ++f)
    r["contact_forces"].push_back(
        {{"geom", feet[f]},
         {"normal_force_rms_error_bw", number(std::sqrt(footErrSq[f] / n) / weight)},
         {"peak_bw", number(footPeak[f] / weight)}});
}

// Centres of pressure of the soles, MuJoCo against the plan, in each sole's own frame (x, y):
// the plan's from solution "contact_forces" (linear between grid points, in the frame at the
// planned state of the grid point), MuJoCo's from its contacts' normal forces (in the frame at
// the simulated state). Compared at the samples where both bear load, so that a sole the plan
// has in stance but MuJoCo lifted (or the reverse) is the contact agreement's to judge.
void copMetrics(const SolutionReplayInput& input, const ReplayOptions& ro, const ReplayResult& res,
                double period, json& r) {
  r["cop_error_rms_m"] = nullptr;
  r["cop_error_max_m"] = nullptr;
  const std::vector<std::string>& feet = ro.footGeoms;
  const Model& model = *input.model;
  const Trajectory& traj = input.trajectory;
  bool any = false;
  for (const auto& phase : input.planCops) any = any || !phase.empty();
  if (!any || feet.empty() || res.samples.empty() || input.planCops.size() != traj.phases.size())
    return;
  std::vector<int> frame(feet.size(), -1);
  for (size_t f = 0; f < feet.size(); ++f) frame[f] = model.frameIndex(feet[f]);
  Data data(model);
  const int nv = model.nv;
  // per phase and contact, the plan's CoP at each grid point in the sole's frame
  std::vector<std::map<std::string, std::vector<Eigen::Vector2d>>> planLocal(traj.phases.size());
  for (size_t p = 0; p < traj.phases.size(); ++p)
    for (const auto& [contact, cops] : input.planCops[p]) {
      const int fr = model.frameIndex(contact);
      if (fr < 0) continue;
      std::vector<Eigen::Vector2d>& local = planLocal[p][contact];
      for (size_t j = 0; j < cops.size(); ++j) {
        forwardKinematics(model, data,
                          traj.phases[p].states.col(static_cast<Eigen::Index>(j)).head(nv));
        local.push_back(framePlacement(model, data, fr).inverse().actPoint(cops[j]).head<2>());
      }
    }
  const double weight = model.totalMass() * model.gravity.norm();
  const double loaded = 0.05 * weight / static_cast<double>(feet.size());
  const double t0 = traj.startTime();
  std::vector<double> sq(feet.size(), 0.0), worst(feet.size(), 0.0);
  std::vector<long> count(feet.size(), 0);
  for (const ReplaySample& smp : res.samples) {
    const double tc = period > 0 ? t0 + std::fmod(std::max(0.0, smp.t - t0), period) : smp.t;
    const int p = std::clamp(traj.phaseAt(tc), 0, static_cast<int>(traj.phases.size()) - 1);
    bool kinematics = false;
    for (size_t f = 0; f < feet.size(); ++f) {
      const auto it = planLocal[p].find(feet[f]);
      if (it == planLocal[p].end() || frame[f] < 0 || f >= smp.footCop.size()) continue;
      if (!smp.footCop[f].allFinite() || smp.footForce[f].z() <= loaded) continue;
      if (plannedForce(input, feet[f], tc).z() <= loaded) continue;
      const TrajectoryPhase& ph = traj.phases[p];
      const int j = ph.interval(tc);
      const double a = ph.times[j], b = ph.times[j + 1];
      const double s = b > a ? std::clamp((tc - a) / (b - a), 0.0, 1.0) : 0.0;
      const Eigen::Vector2d plan = (1.0 - s) * it->second[j] + s * it->second[j + 1];
      if (!kinematics) forwardKinematics(model, data, smp.q.head(nv));
      kinematics = true;
      const Eigen::Vector2d sim =
          framePlacement(model, data, frame[f]).inverse().actPoint(smp.footCop[f]).head<2>();
      const double e = (sim - plan).norm();
      sq[f] += e * e;
      worst[f] = std::max(worst[f], e);
      ++count[f];
    }
  }
  double total = 0.0, max = 0.0;
  long n = 0;
  for (size_t f = 0; f < feet.size(); ++f) {
    total += sq[f];
    max = std::max(max, worst[f]);
    n += count[f];
    if (f < r["contact_forces"].size()) {
      r["contact_forces"][f]["cop_error_rms_m"] =
          count[f] > 0 ? number(std::sqrt(sq[f] / count[f])) : json(nullptr);
      r["contact_forces"][f]["cop_error_max_m"] = count[f] > 0 ? number(worst[f]) : json(nullptr);
    }
  }
  if (n == 0) return;
  r["cop_error_rms_m"] = number(std::sqrt(total / n));
  r["cop_error_max_m"] = number(max);
}

// Touchdown and lift-off timing, MuJoCo against the plan, over the control samples. A planned
// event of a foot (its planned stance starting or ending between two samples) owns the window
// reaching halfway to the foot's previous and next planned events (by as much on the far side for
// the first and last); it is matched with the MuJoCo event of the same kind (the foot's contact
// starting or ending) nearest to it in that window, and counts as missed when there is none (a
// foot that never lifted or never landed). Events whose window runs past the replay's end are not
// judged.
void gaitEventMetrics(const ReplayOptions& ro, const ReplayResult& res, json& r) {
  const char* keys[] = {"touchdown_timing_error_rms_s", "touchdown_timing_error_max_s",
                        "liftoff_timing_error_rms_s",   "liftoff_timing_error_max_s",
                        "gait_events_planned",          "gait_events_missed"};
  for (const char* k : keys) r[k] = nullptr;
  const size_t nFeet = ro.footGeoms.size();
  if (nFeet == 0 || !ro.plannedStance || res.samples.size() < 2) return;
  struct Event {
    double t;
    bool touchdown;
  };
  // per foot, at the sample after each change
  std::vector<std::vector<Event>> planned(nFeet), sim(nFeet);
  for (size_t s = 1; s < res.samples.size(); ++s) {
    const ReplaySample& a = res.samples[s - 1];
    const ReplaySample& b = res.samples[s];
    for (size_t f = 0; f < nFeet; ++f) {
      if (a.footPlanned[f] != b.footPlanned[f])
        planned[f].push_back({b.t, static_cast<bool>(b.footPlanned[f])});
      if (a.footContact[f] != b.footContact[f])
        sim[f].push_back({b.t, static_cast<bool>(b.footContact[f])});
    }
  }
  const double end = res.samples.back().t;
  double sq[2] = {0, 0}, worst[2] = {0, 0};
  int matched[2] = {0, 0}, count = 0, missed = 0;
  for (size_t f = 0; f < nFeet; ++f) {
    const std::vector<Event>& ev = planned[f];
    double footWorst[2] = {-1, -1};
    for (size_t i = 0; i < ev.size(); ++i) {
      const double before = i > 0 ? ev[i].t - ev[i - 1].t : HUGE_VAL;
      const double after = i + 1 < ev.size() ? ev[i + 1].t - ev[i].t : HUGE_VAL;
      const double lo = ev[i].t - 0.5 * (std::isfinite(before) ? before : after);
      const double hi = ev[i].t + 0.5 * (std::isfinite(after) ? after : before);
      if (!std::isfinite(lo) || hi > end) continue;
      const int k = ev[i].touchdown ? 0 : 1;
      ++count;
      double e = HUGE_VAL;
      for (const Event& s : sim[f])
        if (s.touchdown == ev[i].touchdown && s.t >= lo && s.t <= hi &&
            std::abs(s.t - ev[i].t) < std::abs(e))
          e = s.t - ev[i].t;
      if (!std::isfinite(e)) {
        ++missed;
        continue;
      }
      sq[k] += e * e;
      worst[k] = std::max(worst[k], std::abs(e));
      footWorst[k] = std::max(footWorst[k], std::abs(e));
      ++matched[k];
    }
    if (f < r["feet"].size())
      for (int k = 0; k < 2; ++k)
        r["feet"][f][k == 0 ? "touchdown_timing_error_max_s" : "liftoff_timing_error_max_s"] =
            footWorst[k] >= 0 ? json(footWorst[k]) : json(nullptr);
  }
  for (int k = 0; k < 2; ++k) {
    const std::string kind = k == 0 ? "touchdown" : "liftoff";
    r[kind + "_timing_error_rms_s"] =
        matched[k] > 0 ? json(std::sqrt(sq[k] / matched[k])) : json(nullptr);
    r[kind + "_timing_error_max_s"] = matched[k] > 0 ? json(worst[k]) : json(nullptr);
  }
  r["gait_events_planned"] = count;
  r["gait_events_missed"] = count > 0 ? json(missed) : json(nullptr);
}

// Speed and drift cycle by cycle, for a periodic floating-base plan: per completed cycle, the
// base's forward travel (base_x) in MuJoCo against the plan's, and the change over the cycle of
// the horizontal base position error. The endpoint speed error can hide a base that surges and
// swings from cycle to cycle; these do not.
void cycleMetrics(const ReplayMetrics& met, const ReplayResult& res, double period,
                  double controlPeriod, json& r) {
  const char* keys[] = {"forward_speed_error_cycle_mean_relative",
                        "forward_speed_error_cycle_max_relative", "base_drift_per_cycle_mean_m",
                        "base_drift_per_cycle_max_m"};
  for (const char* k : keys) r[k] = nullptr;
  r["cycle_forward_speed_error_relative"] = json::array();
  if (!met.hasBase || period <= 0 || controlPeriod <= 0 || res.samples.empty()) return;
  const long perCycle = std::lround(period / controlPeriod);
  const long cycles = static_cast<long>(met.cycles);
  if (perCycle < 1 || cycles < 1) return;
  const auto error = [&](long i) {
    const ReplaySample& s = res.samples[static_cast<size_t>(i)];
    return Eigen::Vector2d(s.q[0] - s.qPlan[0], s.q[1] - s.qPlan[1]);
  };
  double speedSum = 0.0, speedMax = 0.0, driftSum = 0.0, driftMax = 0.0;
  long counted = 0;
  for (long c = 0; c < cycles; ++c) {
    const long i0 = c * perCycle, i1 = (c + 1) * perCycle;
    if (i1 >= static_cast<long>(res.samples.size())) break;
    const ReplaySample& a = res.samples[static_cast<size_t>(i0)];
    const ReplaySample& b = res.samples[static_cast<size_t>(i1)];
    const double planned = b.qPlan[0] - a.qPlan[0];
    const double drift = (error(i1) - error(i0)).norm();
    driftSum += drift;
    driftMax = std::max(driftMax, drift);
    if (planned != 0.0) {
      const double e = std::abs(b.q[0] - a.q[0] - planned) / std::abs(planned);
      speedSum += e;
      speedMax = std::max(speedMax, e);
      r["cycle_forward_speed_error_relative"].push_back(e);
    }
    ++counted;
  }
  if (counted == 0) return;
  const size_t speeds = r["cycle_forward_speed_error_relative"].size();
  if (speeds > 0) {
    r["forward_speed_error_cycle_mean_relative"] = number(speedSum / static_cast<double>(speeds));
    r["forward_speed_error_cycle_max_relative"] = number(speedMax);
  }
  r["base_drift_per_cycle_mean_m"] = number(driftSum / static_cast<double>(counted));
  r["base_drift_per_cycle_max_m"] = number(driftMax);
}

}  // namespace

std::vector<TendonPath> drawnMuscles(const MuscleModel& muscles) {
  std::vector<TendonPath> out;
  for (const MuscleParameters& mu : muscles.muscles) {
    if (mu.path.empty()) continue;
    TendonPath t;
    t.name = mu.name;
    for (const MusclePathPoint& p : mu.path) t.points.push_back({p.frame, p.point});
    t.width = 0.016;
    out.push_back(t);
  }
  return out;
}

Vec3 plannedContactForce(const Trajectory& plan,
                         const std::vector<std::map<std::string, std::vector<Vec3>>>& planForces,
                         const std::string& contact, double t) {
  const int p = std::clamp(plan.phaseAt(t), 0, static_cast<int>(plan.phases.size()) - 1);
  if (static_cast<size_t>(p) >= planForces.size()) return Vec3::Zero();
  const auto it = planForces[p].find(contact);
  if (it == planForces[p].end()) return Vec3::Zero();
  const TrajectoryPhase& ph = plan.phases[p];
  const int j = ph.interval(t);
  const double t0 = ph.times[j], t1 = ph.times[j + 1];
  const double s = t1 > t0 ? std::clamp((t - t0) / (t1 - t0), 0.0, 1.0) : 0.0;
  return (1.0 - s) * it->second[j] + s * it->second[j + 1];
}

void checkReplayInput(const SolutionReplayInput& input) {
  if (!input.model) throw SolutionError("replay: no model");
  const Model& model = *input.model;
  const Trajectory& traj = input.trajectory;
  if (!input.solutionJoints.empty() && input.solutionJoints != model.jointName)
    throw SolutionError("the solution is for a model with joints [" + joined(input.solutionJoints) +
                        "], but the model '" + model.name + "' has [" + joined(model.jointName) +
                        "]");
  try {
    traj.validate();
  } catch (const std::invalid_argument& e) {
    throw SolutionError(std::string("trajectory: ") + e.what());
  }
  if (traj.phases.empty()) throw SolutionError("the trajectory has no phases");
  for (const auto& ph : traj.phases) trajectoryLayout(model, input.muscles.get(), ph);
}

SolutionReplay replaySolution(const SolutionReplayInput& input,
                              const SolutionReplayOptions& options) {
  checkReplayInput(input);
  const Model& model = *input.model;
  const Trajectory& traj = input.trajectory;

  ReplaySetup setup = replaySetup(input, options);
  const bool muscles = static_cast<bool>(input.muscles);
  const bool inLoop = muscles && setup.musclesInLoop;

  // the simulated robot: the plan's, or replay.model loaded the same way with the same drives
  std::shared_ptr<const Model> plant = input.model;
  if (!setup.plantUrdf.empty()) {
    Model other;
    try {
      other = loadUrdf(setup.plantUrdf, input.urdfOptions);
      applyActuators(other, input.actuators);
    } catch (const std::exception& e) {
      throw InputFileError(input.configFile + ": replay.model: " + e.what());
    }
    if (other.jointName != model.jointName)
      throw InputFileError(input.configFile + ": replay.model: " + setup.plantUrdf +
                           " has joints [" + joined(other.jointName) + "], the plan's model [" +
                           joined(model.jointName) + "]");
    plant = std::make_shared<const Model>(std::move(other));
  }
  std::shared_ptr<const MuscleModel> plantMuscles = input.muscles;
  if (muscles && setup.muscleStrength != 1.0) {
    auto weaker = std::make_shared<MuscleModel>(*input.muscles);
    for (auto& mu : weaker->muscles) mu.maxIsometricForce *= setup.muscleStrength;
    plantMuscles = weaker;
  }
  // torque bounds: the plan's, within the simulated drives' effort limits
  ReplayOptions& ro = setup.replay;
  ro.torqueLower = VecX::Constant(model.nv, -HUGE_VAL);
  ro.torqueUpper = VecX::Constant(model.nv, HUGE_VAL);
  json beyondDrive = json::array();
  for (int i = 0; i < model.nv; ++i) {
    if (!model.actuated[i]) continue;
    const auto it = input.controlLimits.find(model.jointName[i]);
    const double lo = it != input.controlLimits.end() ? it->second.first : -model.effortLimit[i];
    const double hi = it != input.controlLimits.end() ? it->second.second : model.effortLimit[i];
    const double e = plant->effortLimit[i];
    if (lo < -e || hi > e) beyondDrive.push_back(model.jointName[i]);
    ro.torqueLower[i] = std::max(lo, -e);
    ro.torqueUpper[i] = std::min(hi, e);
  }
  setup.mjcf.ctrlLower.assign(ro.torqueLower.data(), ro.torqueLower.data() + model.nv);
  setup.mjcf.ctrlUpper.assign(ro.torqueUpper.data(), ro.torqueUpper.data() + model.nv);

  SolutionReplay out;
  if (options.terrainCells > 0) {
    setup.mjcf.terrainCells = options.terrainCells;
    setup.mjcf.terrainHalfSize = options.terrainHalfSize;
    setup.mjcf.terrainMaxHeight = options.terrainMaxHeight;
  }
  // the muscles drawn along their paths, coloured per frame by activation
  if (muscles) setup.mjcf.tendons = drawnMuscles(*input.muscles);
  // the ball rests where the plan's striker ends, just ahead of it
  BallPlacement ballPlacement;
  if (setup.ball) {
    const TrajectoryPhase& last = traj.phases.back();
    const TrajectoryLayout layout = trajectoryLayout(model, input.muscles.get(), last);
    Eigen::VectorXd x(last.nx());
    last.state(last.endTime(), x);
    VecX qEnd(model.nv), vEnd(model.nv);
    for (int i = 0; i < model.nv; ++i) qEnd[i] = x[layout.q[i]], vEnd[i] = x[layout.v[i]];
    try {
      ballPlacement = placeBall(model, *setup.ball, qEnd, vEnd);
    } catch (const std::invalid_argument& e) {
      throw InputFileError(input.configFile + ": " + setup.ballKey + ": " + e.what());
    }
    setup.mjcf.ball = ballOptions(*setup.ball, ballPlacement);
  }
  try {
    out.mjcf = exportMjcf(*plant, setup.mjcf);
  } catch (const std::invalid_argument& e) {
    if (!setup.ball) throw;
    throw InputFileError(input.configFile + ": " + setup.ballKey + ": " + e.what());
  }
  const ModelPtr m = loadXmlString(out.mjcf, "model.xml");
  // a height-field floor starts flat at the floor's height (MjcfOptions::terrainCells)
  for (int i = 0; i < m->nhfielddata; ++i) m->hfield_data[i] = 0.5f;
  const Replayer replayer(*plant, m.get());

  // the plan: one pass, or `cycles` cycles of a periodic plan
  Reference reference = trajectoryReference(
      input.model, traj, input.muscles,
      muscles && !inLoop ? MuscleFeedforward::PlannedTorque : MuscleFeedforward::None);
  const double t0 = traj.startTime(), planDuration = traj.endTime() - t0;
  ro.startTime = t0;
  ro.recordSamples = true;
  const double controlPeriod =
      std::lround(1.0 / ro.controlRate / m->opt.timestep) * m->opt.timestep;
  const bool periodic = setup.period > 0;
  double period = periodic ? setup.period : planDuration;
  if (periodic) {
    if (setup.period > planDuration + 1e-9)
      throw SolutionError("replay.periodic.period " + std::to_string(setup.period) +
                          " s is longer than the plan (" + std::to_string(planDuration) + " s)");
    reference = periodicReference(reference, t0, setup.period, setup.shift);
    ro.duration = setup.cycles * setup.period;
  } else {
    ro.duration = planDuration;
  }
  if (controlPeriod > 0)
    ro.duration = std::floor(ro.duration / controlPeriod + 1e-9) * controlPeriod;
  ro.cyclePeriod = periodic ? period : std::max(ro.duration, 1e-12);
  // planned contacts by phase (periodic: within the cycle)
  const bool hasSchedule = [&] {
    for (const auto& ph : traj.phases)
      if (!ph.contacts.empty()) return true;
    return false;
  }();
  if (hasSchedule && !ro.footGeoms.empty()) {
    const std::vector<std::string> feet = ro.footGeoms;
    ro.plannedStance = [traj, feet, t0, periodic, period](double t, int foot) {
      double tc = t;
      if (periodic) tc = t0 + std::fmod(std::max(0.0, t - t0), period);
      const int p = std::clamp(traj.phaseAt(tc), 0, static_cast<int>(traj.phases.size()) - 1);
      const auto& c = traj.phases[p].contacts;
      return std::find(c.begin(), c.end(), feet[foot]) != c.end();
    };
  }
  std::unique_ptr<MuscleActuator> actuator;
  if (inLoop) {
    actuator = std::make_unique<MuscleActuator>(plant, plantMuscles, traj);
    ro.actuatorModel = actuator.get();
  }
  // a perturbed plant or controller (ro.startTime and ro.duration are set)
  if (options.perturb) {
    options.perturb(*m, ro);
    const DataPtr scratch = makeData(m.get());
    mj_setConst(m.get(), scratch.get());
  }
  out.result = replayer.run(reference, ro);
  const ReplayMetrics& met = out.result.metrics;

  json r = metricsJson(model, met, periodic || hasSchedule);
  // base height: RMS of z* − z over the samples (floating base: q[2] is base_z)
  if (met.hasBase && !out.result.samples.empty()) {
    double sq = 0.0;
    for (const auto& smp : out.result.samples) sq += std::pow(smp.qPlan[2] - smp.q[2], 2);
    r["base_height_rms_m"] = number(std::sqrt(sq / out.result.samples.size()));
  } else {
    r["base_height_rms_m"] = nullptr;
  }
  contactForceMetrics(input, ro, out.result, periodic ? period : 0.0, setup.mjcf.friction[0], r);
  copMetrics(input, ro, out.result, periodic ? period : 0.0, r);
  gaitEventMetrics(ro, out.result, r);
  cycleMetrics(met, out.result, periodic ? period : 0.0, controlPeriod, r);
  const json& pc = input.planChecks;
  const bool checked = pc.is_object();
  r["plan_state_bounds_violated_fraction"] =
      checked ? pc.at("state_bounds").at("violated_fraction") : json(nullptr);
  r["plan_path_violated_fraction"] = checked ? pc.at("path_violated_fraction") : json(nullptr);
  r["plan_reintegration_drift_max"] =
      checked ? pc.at("reintegration").at("position_drift_max") : json(nullptr);
  r["open_loop"] = ro.openLoop;
  r["mode"] = !muscles ? "torque" : (inLoop ? "muscles_in_loop" : "muscle_torque_feedforward");
  r["duration_s"] = ro.duration;
  r["plan_duration_s"] = planDuration;
  r["periodic"] = periodic;
  r["cycles_requested"] = periodic ? setup.cycles : 1;
  r["period_s"] = period;
  r["timestep_s"] = m->opt.timestep;
  r["control_rate_hz"] = ro.controlRate;
  r["servo"] = ro.servo;
  r["latency_s"] = ro.latency;
  r["command_latency_s"] = ro.commandLatency;
  r["sensor_noise"] = {
      {"position", ro.positionNoise}, {"velocity", ro.velocityNoise}, {"seed", ro.seed}};
  r["plant_model"] = setup.plantUrdf.empty() ? json(nullptr) : json(setup.plantUrdf);
  r["plant_mass_kg"] = plant->totalMass();
  r["plan_mass_kg"] = model.totalMass();
  if (muscles) r["muscle_strength"] = setup.muscleStrength;
  // joints whose planned torque bounds exceed what the simulated drive can give
  r["torque_bounds_beyond_drive"] = beyondDrive;
  json gains = json::object();
  for (int i = 0; i < model.nv; ++i)
    if (model.actuated[i])
      gains[model.jointName[i]] = {{"kp", ro.openLoop ? 0.0 : ro.kp[i]},
                                   {"kd", ro.openLoop ? 0.0 : ro.kd[i]}};
  r["gains"] = gains;
  if (inLoop) {
    const double reserve = met.controllerTorqueRms, muscle = met.actuatorModelTorqueRms;
    r["muscles"] = {
        {"reserve_torque_rms_nm", number(reserve)},
        {"muscle_torque_rms_nm", number(muscle)},
        {"reserve_to_muscle_ratio", muscle > 0 ? number(reserve / muscle) : json(nullptr)},
        {"calcium_max_deviation", number(actuator->maxCalciumDeviation())}};
    r["reserve_torque_rms_nm"] = number(reserve);
    r["muscle_torque_rms_nm"] = number(muscle);
    r["reserve_to_muscle_ratio"] = muscle > 0 ? number(reserve / muscle) : json(nullptr);
  }
  // the same replay without feedback, for comparison
  if (!ro.openLoop && setup.compareOpenLoop && options.compareOpenLoop) {
    ReplayOptions open = ro;
    open.openLoop = true;
    open.recordSamples = false;
    std::unique_ptr<MuscleActuator> openActuator;
    if (inLoop) {
      openActuator = std::make_unique<MuscleActuator>(plant, plantMuscles, traj);
      open.actuatorModel = openActuator.get();
    }
    const ReplayMetrics om = replayer.run(reference, open).metrics;
    r["open_loop_joint_rms_rad"] = number(om.jointRms);
    r["open_loop_joint_max_rad"] = number(om.jointMax);
    r["open_loop_fell"] = om.fell;
  }
  if (setup.ball && !out.result.samples.empty()) {
    const BallSpec& b = *setup.ball;
    out.strike = simulateStrike(*plant, m.get(), out.result.samples.back(), ballPlacement,
                                b.striker, b.followThrough, 1.0 / 600);
    const StrikeResult& st = out.strike;
    r["ball"] = {{"striker", b.striker},
                 {"radius_m", b.radius},
                 {"mass_kg", b.mass},
                 {"position_m",
                  {ballPlacement.centre.x(), ballPlacement.centre.y(), ballPlacement.centre.z()}},
                 {"follow_through_s", b.followThrough},
                 {"hit", st.hit},
                 {"contact_start_s", st.hit ? json(st.contactStart) : json(nullptr)},
                 {"contact_end_s", st.hit ? json(st.contactEnd) : json(nullptr)},
                 {"planned_foot_speed_m_s", number(ballPlacement.strikerVelocity.norm())}};
    r["ball_hit"] = st.hit;
    r["ball_speed_m_s"] = number(st.ballSpeed);
    r["foot_speed_at_impact_m_s"] = number(st.footSpeed);
    r["ball_to_foot_speed_ratio"] =
        st.hit && st.footSpeed > 0 ? number(st.ballSpeed / st.footSpeed) : json(nullptr);
  }
  out.report["scenario"] = input.name;
  out.report["model"] = {{"name", model.name},
                         {"joints", model.jointName},
                         {"floating_base", model.floatingBase},
                         {"muscles", muscles}};
  out.report["replay"] = r;
  if (options.recordTimeseries) out.timeseriesCsv = timeseriesCsv(model, ro, out.result, inLoop);
  return out;
}

void writeReplayOutputs(const std::string& dir, const SolutionReplay& replay) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the directory: " + ec.message());
  const fs::path d(dir);
  writeFileAtomically((d / "model.xml").string(), replay.mjcf);
  writeFileAtomically((d / "timeseries.csv").string(), replay.timeseriesCsv);
  writeFileAtomically((d / "report.json").string(), replay.report.dump(1) + "\n");
}

}  // namespace colloco::mj
