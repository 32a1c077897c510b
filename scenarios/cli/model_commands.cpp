// `colloco model` and `colloco dynamics`.
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "commands.hpp"
#include "json_util.hpp"

namespace colloco::cli {

void requireUtf8(const std::string& text, const std::string& path) {
  const size_t bad = firstInvalidUtf8(text);
  if (bad != std::string::npos)
    throw InputError(path + ":" + std::to_string(lineAt(text, bad)) +
                     ": not valid UTF-8 (byte offset " + std::to_string(bad) + ")");
}

std::string readFile(const std::string& path) {
  std::string text;
  const std::string error = readWholeFile(path, text);
  if (!error.empty()) throw InputError(path + ": cannot read the file: " + error);
  requireUtf8(text, path);
  return text;
}

nlohmann::json readJsonFile(const std::string& path) {
  try {
    return nlohmann::json::parse(readFile(path));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path + ": not valid JSON: " + e.what());
  }
}

std::string scenarioOfSolution(const nlohmann::json& solution, const std::string& solutionFile) {
  const nlohmann::json resolved = scenario::resolveSolutionPaths(solution, solutionFile);
  const std::string file = resolved.value("scenario", nlohmann::json::object()).value("file", "");
  if (file.empty()) throw InputError(solutionFile + ": names no scenario file; give --scenario");
  return file;
}

namespace {

std::string limitText(double lo, double hi) {
  if (std::isinf(lo) && std::isinf(hi)) return "unlimited";
  std::ostringstream s;
  s << "[" << lo << ", " << hi << "]";
  return s.str();
}

std::string vecText(const Vec3& v) {
  std::ostringstream s;
  s << std::setprecision(4) << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return s.str();
}

// Reads one of "q", "v", "tau" from the state file: an object joint name → number.
VecX readJointVector(const Model& model, const nlohmann::json& state, const std::string& key,
                     const std::string& file) {
  VecX x = VecX::Zero(model.nv);
  if (!state.contains(key)) return x;
  const auto& obj = state.at(key);
  if (!obj.is_object()) {
    throw InputError(file + ": key \"" + key + "\": expected an object from joint name to number");
  }
  for (auto it = obj.begin(); it != obj.end(); ++it) {
    const int i = model.jointIndex(it.key());
    if (i < 0) {
      throw InputError(file + ": key \"" + key + "\": unknown joint \"" + it.key() + "\" (model " +
                       model.name + " has: " + joinNames(model.jointName) + ")");
    }
    if (!it.value().is_number()) {
      throw InputError(file + ": key \"" + key + "\".\"" + it.key() + "\": expected a number");
    }
    x[i] = it.value().get<double>();
    if (!std::isfinite(x[i])) {
      throw InputError(file + ": key \"" + key + "\".\"" + it.key() + "\": not a finite number");
    }
  }
  return x;
}

// NumericalError naming the model, the state file and the first joint of `x` that is not finite.
void requireFinite(const Model& model, const std::string& stateFile, const std::string& what,
                   const VecX& x) {
  for (int i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) continue;
    std::ostringstream value;
    value << x[i];
    throw NumericalError(model.sourceFile + ": model " + model.name + ": " + what + " of joint '" +
                         model.jointName[i] + "' is " + value.str() + " at the state in " +
                         stateFile + " (the state's magnitudes overflow the dynamics)");
  }
}

}  // namespace

void printModel(const Model& model, std::ostream& out) {
  out << "model " << model.name << " (" << model.sourceFile << ")\n";
  out << "  root link " << model.rootLink
      << (model.floatingBase ? ", floating base" : ", fixed to the world") << "\n";
  out << "  dof " << model.nv << ", bodies " << model.nbodies << ", total mass "
      << std::setprecision(6) << model.totalMass() << " kg\n";
  out << "  joints (model order):\n";
  for (int i = 0; i < model.nbodies; ++i) {
    out << "    " << std::setw(2) << i << "  " << std::left << std::setw(20) << model.jointName[i]
        << std::right << (model.jointType[i] == JointType::Revolute ? " revolute " : " prismatic")
        << "  axis " << vecText(model.axis[i]) << "  parent "
        << (model.parent[i] >= 0 ? model.jointName[model.parent[i]] : std::string("world"))
        << "  body " << model.bodyName[i] << "  mass " << model.inertia[i].mass << "  range "
        << limitText(model.lowerLimit[i], model.upperLimit[i]) << "  velocity "
        << model.velocityLimit[i] << "  effort " << model.effortLimit[i] << "  damping "
        << model.damping[i] << "  friction " << model.coulombFriction[i]
        << (model.actuated[i] ? "" : "  (not actuated)") << "\n";
  }
  for (const auto& [name, value] : model.lockedJoints)
    out << "  locked joint " << name << " at " << value << "\n";
  out << "  frames:\n";
  for (const auto& f : model.frames) {
    out << "    " << std::left << std::setw(22) << f.name << std::right << " on "
        << (f.body >= 0 ? model.bodyName[f.body] : std::string("world")) << " at "
        << vecText(f.placement.p) << (f.isLink ? "" : "  (added)") << "\n";
  }
}

nlohmann::json modelJson(const Model& model) {
  nlohmann::json j;
  j["name"] = model.name;
  j["file"] = model.sourceFile;
  j["floating_base"] = model.floatingBase;
  j["dof"] = model.nv;
  j["total_mass"] = model.totalMass();
  j["friction_smoothing_speed"] = model.frictionSmoothingSpeed;
  for (int i = 0; i < model.nbodies; ++i) {
    nlohmann::json jj;
    jj["name"] = model.jointName[i];
    jj["type"] = model.jointType[i] == JointType::Revolute ? "revolute" : "prismatic";
    jj["axis"] = {model.axis[i].x(), model.axis[i].y(), model.axis[i].z()};
    jj["parent"] = model.parent[i] >= 0 ? nlohmann::json(model.jointName[model.parent[i]])
                                        : nlohmann::json(nullptr);
    jj["body"] = model.bodyName[i];
    jj["lower"] = jsonNumber(model.lowerLimit[i]);
    jj["upper"] = jsonNumber(model.upperLimit[i]);
    jj["velocity"] = jsonNumber(model.velocityLimit[i]);
    jj["effort"] = jsonNumber(model.effortLimit[i]);
    jj["actuated"] = static_cast<bool>(model.actuated[i]);
    jj["damping"] = model.damping[i];
    jj["friction"] = model.coulombFriction[i];
    j["joints"].push_back(jj);
  }
  j["locked_joints"] = nlohmann::json::object();
  for (const auto& [name, value] : model.lockedJoints) j["locked_joints"][name] = value;
  for (const auto& f : model.frames) {
    j["frames"].push_back(
        {{"name", f.name},
         {"body", f.body >= 0 ? model.bodyName[f.body] : "world"},
         {"position", {f.placement.p.x(), f.placement.p.y(), f.placement.p.z()}}});
  }
  return j;
}

nlohmann::json dynamicsJson(const Model& model, const std::string& stateFile,
                            const std::string& stateText, bool massMatrix, bool derivatives) {
  nlohmann::json state;
  try {
    state = nlohmann::json::parse(stateText);
  } catch (const nlohmann::json::exception& e) {
    // parse errors, and numbers beyond a double (out_of_range.406)
    throw InputError(stateFile + ": not valid JSON: " + e.what());
  }
  if (!state.is_object()) throw InputError(stateFile + ": expected a JSON object");
  for (auto it = state.begin(); it != state.end(); ++it) {
    if (it.key() != "q" && it.key() != "v" && it.key() != "tau") {
      throw InputError(stateFile + ": unknown key \"" + it.key() + "\" (expected q, v, tau)");
    }
  }
  const VecX q = readJointVector(model, state, "q", stateFile);
  const VecX v = readJointVector(model, state, "v", stateFile);
  const VecX tau = readJointVector(model, state, "tau", stateFile);
  Data data(model);
  nlohmann::json out;
  out["model"] = model.name;
  out["joints"] = model.jointName;
  const VecX qdd = aba(model, data, q, v, tau);
  requireFinite(model, stateFile, "qdd", qdd);
  out["qdd"] = jointObject(model, qdd);
  if (massMatrix) {
    crba(model, data, q);
    const MatX M = data.M;
    const VecX bias = nonLinearEffects(model, data, q, v);
    if (!M.allFinite())
      throw NumericalError(model.sourceFile + ": model " + model.name +
                           ": the mass matrix at the state in " + stateFile + " is not finite");
    requireFinite(model, stateFile, "bias", bias);
    out["mass_matrix"] = matrixJson(M);
    out["bias"] = jointObject(model, bias);
  }
  if (derivatives) {
    addDerivativesJson(model, q, v, tau, out);
    for (const char* key : {"dqdd_dq", "dqdd_dv", "dqdd_dtau"}) {
      for (const auto& row : out[key])
        for (const auto& x : row)
          if (!x.is_number() || !std::isfinite(x.get<double>()))
            throw NumericalError(model.sourceFile + ": model " + model.name + ": " + key +
                                 " at the state in " + stateFile + " is not finite");
    }
  }
  return out;
}

void addModelCommands(CLI::App& app, int& exitCode) {
  auto* model = app.add_subcommand("model", "summarize a URDF model: joints, limits, mass, frames");
  static std::string modelFile;
  static bool floating = false, asJson = false, balance = false;
  static std::vector<std::string> locks;
  model->add_option("file", modelFile, "URDF file")->required();
  model->add_flag("--floating-base", floating, "add a six-dof floating base above the root link");
  model->add_option("--lock", locks,
                    "hold a joint fixed at a position, NAME=VALUE [rad or m] (repeatable)");
  model->add_flag("--balance-inertia", balance,
                  "replace principal moments that violate the triangle inequality by their mean");
  model->add_flag("--json", asJson, "print JSON instead of text");
  model->callback([&exitCode] {
    exitCode = withContext(modelFile, [] {
      UrdfOptions options;
      options.floatingBase = floating;
      options.balanceInertia = balance;
      for (const std::string& lock : locks) {
        const size_t eq = lock.find('=');
        const std::string name = lock.substr(0, eq);
        double value = 0.0;
        size_t used = 0;
        try {
          if (eq != std::string::npos) value = std::stod(lock.substr(eq + 1), &used);
        } catch (const std::exception&) {
          used = 0;
        }
        if (eq == std::string::npos || name.empty() || used == 0 || used != lock.size() - eq - 1 ||
            !std::isfinite(value)) {
          throw InputError("--lock " + lock + ": expected NAME=VALUE with a finite number");
        }
        if (!options.lockedJoints.emplace(name, value).second)
          throw InputError("--lock " + lock + ": joint '" + name + "' is locked twice");
      }
      const Model m = loadUrdf(modelFile, options);
      if (asJson) {
        std::cout << modelJson(m).dump(2) << "\n";
      } else {
        printModel(m, std::cout);
      }
      return static_cast<int>(kOk);
    });
  });

  auto* dyn = app.add_subcommand("dynamics", "forward dynamics of a model at a state, as JSON");
  static std::string dynModel, stateFile;
  static bool dynFloating = false, massMatrix = false, derivatives = false;
  dyn->add_option("--model", dynModel, "URDF file")->required();
  dyn->add_option("--state", stateFile, "JSON with \"q\", \"v\", \"tau\": joint name → value")
      ->required();
  dyn->add_flag("--floating-base", dynFloating, "add a six-dof floating base");
  dyn->add_flag("--mass-matrix", massMatrix, "also print the mass matrix and the bias forces");
  dyn->add_flag("--derivatives", derivatives, "also print dqdd_dq, dqdd_dv, dqdd_dtau");
  dyn->callback([&exitCode] {
    exitCode = withContext(dynModel + " (state " + stateFile + ")", [] {
      const Model m = loadUrdf(dynModel, {dynFloating});
      const nlohmann::json out =
          dynamicsJson(m, stateFile, readFile(stateFile), massMatrix, derivatives);
      std::cout << out.dump(2) << "\n";
      return static_cast<int>(kOk);
    });
  });
}

}  // namespace colloco::cli
