// The Python module colloco (imported through the package colloco/, which re-exports _colloco).
//
// NumPy in and out: a C-contiguous float64 array argument is used in place (other dtypes, lists
// or strides are converted once). Results of the dynamics are read-only views of the Data's
// buffers, one array object per result (like the C++ API, they are overwritten by the next call
// on the same Data; .copy() keeps them). Scenario solves and replays release the GIL.
//
// Errors: ModelError (URDF), InputError (scenario or input files, the CLI's exit code 2),
// SolutionError (a solution that cannot be replayed), SolverError (no convergence, exit code 3);
// their messages are those the `colloco` CLI prints after "colloco: error: ". Bad dimensions are
// ValueError, unknown joint or frame names KeyError.
#include <pybind11/eigen.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/crba.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/derivatives.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/render.hpp"
#include "colloco/mujoco/solution_replay.hpp"
#include "colloco/mujoco/video.hpp"
#include "colloco/nlp/ipopt_solver.hpp"
#include "colloco/run/robustness.hpp"
#include "colloco/run/run.hpp"
#include "colloco/scenario/builder.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/scenario/solution_paths.hpp"
#include "colloco/util/yaml_reader.hpp"

namespace py = pybind11;
using namespace colloco;

namespace {

using ConstVec = Eigen::Ref<const VecX>;

/// The solver did not converge (the CLI's exit code 3).
class SolverError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Data and DerivativeData of one model, with the sizes that identify the model.
struct Workspace {
  explicit Workspace(const Model& model) : data(model), ddata(model) {}
  Data data;
  DerivativeData ddata;
};

/// The Python Data: the workspace, shared with the NumPy views of its results (one view per
/// result, made on first use: the buffers never move), and the sizes of its model.
struct PyData {
  explicit PyData(const Model& model)
      : workspace(std::make_shared<Workspace>(model)),
        data(workspace->data),
        ddata(workspace->ddata),
        nv(model.nv),
        nbodies(model.nbodies),
        nframes(static_cast<int>(model.frames.size())) {}
  PyData(const PyData&) = delete;
  PyData& operator=(const PyData&) = delete;
  std::shared_ptr<Workspace> workspace;
  Data& data;
  DerivativeData& ddata;
  int nv, nbodies, nframes;
  std::map<const void*, py::object> views;
};

/// The read-only NumPy view of `x` (a result in d's workspace), the same array object on every
/// call. The views keep the workspace alive, not the PyData (no reference cycle).
template <typename T>
py::object resultView(PyData& d, const T& x) {
  auto it = d.views.find(x.data());
  if (it != d.views.end()) return it->second;
  py::capsule owner(new std::shared_ptr<Workspace>(d.workspace),
                    [](void* p) { delete static_cast<std::shared_ptr<Workspace>*>(p); });
  const auto rows = static_cast<py::ssize_t>(x.rows()), cols = static_cast<py::ssize_t>(x.cols());
  const auto item = static_cast<py::ssize_t>(sizeof(double));
  py::array a;
  if constexpr (T::ColsAtCompileTime == 1) {
    a = py::array_t<double>({rows}, {item}, x.data(), owner);
  } else {
    static_assert(!T::IsRowMajor, "column-major results");
    a = py::array_t<double>({rows, cols}, {item, item * rows}, x.data(), owner);
  }
  a.attr("setflags")(py::arg("write") = false);
  d.views.emplace(x.data(), a);
  return std::move(a);
}

/// A float64 NumPy argument, used in place when C-contiguous float64 (converted once otherwise).
using Vec = py::array_t<double, py::array::c_style | py::array::forcecast>;

void checkData(const Model& model, const PyData& d) {
  if (d.nv != model.nv || d.nbodies != model.nbodies ||
      d.nframes != static_cast<int>(model.frames.size())) {
    throw py::value_error("Data was made for another model (nv " + std::to_string(d.nv) +
                          ", model '" + model.name + "' has nv " + std::to_string(model.nv) + ")");
  }
}

void checkVector(const Model& model, const ConstVec& x, const char* name) {
  if (x.size() != model.nv) {
    throw py::value_error(std::string(name) + ": expected " + std::to_string(model.nv) +
                          " values (model '" + model.name + "' has nv " + std::to_string(model.nv) +
                          "), got " + std::to_string(x.size()));
  }
}

/// `a` as an Eigen vector of dim model.nv (no copy); ValueError naming `name` otherwise.
Eigen::Map<const VecX> mapVector(const Model& model, const Vec& a, const char* name) {
  if (a.ndim() != 1) {
    throw py::value_error(std::string(name) + ": expected a 1-D array of " +
                          std::to_string(model.nv) + " values, got " + std::to_string(a.ndim()) +
                          " dimensions");
  }
  Eigen::Map<const VecX> x(a.data(), a.shape(0));
  checkVector(model, x, name);
  return x;
}

std::string joinNames(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

int frameId(const Model& model, const py::object& frame) {
  if (py::isinstance<py::str>(frame)) {
    const std::string name = frame.cast<std::string>();
    const int i = model.frameIndex(name);
    if (i < 0) {
      std::vector<std::string> names;
      for (const auto& f : model.frames) names.push_back(f.name);
      throw py::key_error("unknown frame '" + name + "' (model " + model.name +
                          " has: " + joinNames(names) + ")");
    }
    return i;
  }
  const int i = frame.cast<int>();
  if (i < 0 || i >= static_cast<int>(model.frames.size())) {
    throw py::index_error("frame index " + std::to_string(i) + " out of range 0.." +
                          std::to_string(model.frames.size() - 1));
  }
  return i;
}

py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

Eigen::Matrix4d homogeneous(const SE3& X) {
  Eigen::Matrix4d T = Eigen::Matrix4d::Identity();
  T.topLeftCorner<3, 3>() = X.R;
  T.topRightCorner<3, 1>() = X.p;
  return T;
}

/// A loaded scenario (shared by the solutions and reports made from it).
struct PyScenario {
  std::shared_ptr<const scenario::Scenario> scenario;
  run::RunScenario run;
};

/// A solved scenario: the solve's result and its solution document (paths relative to the
/// working directory).
struct PySolution {
  std::shared_ptr<const scenario::Scenario> scenario;
  scenario::ScenarioSolution solution;
  nlohmann::json document;
  std::pair<double, double> interval;  ///< steady-clock seconds around the solve
};

/// Seconds of the monotonic clock (CLOCK_MONOTONIC, the clock of Python's time.monotonic()).
double now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

/// Solves without the GIL (with it only when `releaseGil` is false: tests measure the
/// difference).
void solveInto(PySolution& sol, const scenario::Scenario& sc, int grid, bool releaseGil) {
  std::optional<py::gil_scoped_release> release;
  if (releaseGil) release.emplace();
  sol.interval.first = now();
  sol.solution = scenario::optimizeScenario(sc, grid);
  sol.document = scenario::solutionJson(sc, sol.solution);
  sol.interval.second = now();
}

/// A replay in MuJoCo, validated.
struct PyReport {
  std::shared_ptr<const PyScenario> scenario;
  run::ValidatedReplay replay;
  std::string outDir;
  std::pair<double, double> interval;  ///< steady-clock seconds around the replay
};

/// `doc` in the stored form of DIR/solution.json, written there atomically.
void writeSolution(const nlohmann::json& doc, const std::string& path) {
  scenario::writeJsonAtomically(scenario::relativeSolutionPaths(doc, path), path);
}

std::string notConverged(const SolveReport& r, const std::string& path) {
  return "the solver did not converge (Ipopt status " + r.status + "); the last iterate is in " +
         path;
}

std::string defaultOutDir(const std::string& outDir, const std::string& name) {
  return outDir.empty() ? (std::filesystem::path("renders") / name).string() : outDir;
}

/// Writes DIR/solution.json, replays, validates and writes DIR/report.json, timeseries.csv and
/// model.xml, as `colloco run --no-render` does. Runs without the GIL (with it only when
/// `releaseGil` is false: tests measure the difference).
std::shared_ptr<PyReport> replayInto(const std::shared_ptr<const PyScenario>& sc,
                                     const PySolution& sol, const std::string& outDir,
                                     bool releaseGil = true) {
  auto report = std::make_shared<PyReport>();
  report->scenario = sc;
  report->outDir = defaultOutDir(outDir, sc->run.name);
  const std::string path = (std::filesystem::path(report->outDir) / "solution.json").string();
  std::optional<py::gil_scoped_release> release;
  if (releaseGil) release.emplace();
  writeSolution(sol.document, path);
  const nlohmann::json stored = scenario::relativeSolutionPaths(sol.document, path);
  nlohmann::json header;
  header["scenario"] = {{"name", sc->run.name}, {"file", sc->run.file}};
  header["nlp"] = stored["nlp"];
  header["solve"] = stored["solve"];
  if (!sol.solution.result.report.converged) {
    scenario::writeJsonAtomically(header,
                                  (std::filesystem::path(report->outDir) / "report.json").string());
    throw SolverError(notConverged(sol.solution.result.report, path));
  }
  report->interval.first = now();
  report->replay = run::replayAndValidate(sc->run, path, header);
  report->interval.second = now();
  mj::writeReplayOutputs(report->outDir, report->replay.replay);
  return report;
}

py::dict sizesDict(const NlpSizes& s) {
  py::dict d;
  d["variables"] = s.variables;
  d["equality_constraints"] = s.equalityConstraints;
  d["inequality_constraints"] = s.inequalityConstraints;
  d["jacobian_nonzeros"] = s.jacobianNonZeros;
  d["grid_points"] = s.gridPoints;
  return d;
}

/// Rows of `m` by name (names[i] is row i); unnamed rows are "x<i>".
py::dict rowsByName(const Eigen::MatrixXd& m, const std::vector<std::string>& names,
                    const char* prefix) {
  py::dict d;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    const std::string key = i < static_cast<Eigen::Index>(names.size())
                                ? names[i]
                                : std::string(prefix) + std::to_string(i);
    d[py::str(key)] = Eigen::VectorXd(m.row(i).transpose());
  }
  return d;
}

}  // namespace

PYBIND11_MODULE(_colloco, m) {
  m.doc() =
      "colloco: rigid-body dynamics with exact derivatives, multi-phase trajectory optimisation "
      "by direct collocation (Ipopt), and validation of the plans in MuJoCo.";
  m.attr("__version__") = COLLOCO_VERSION;

  // ---- exceptions -------------------------------------------------------------------------
  static py::exception<std::runtime_error> error(m, "Error", PyExc_RuntimeError);
  error.doc() = "Base class of colloco's errors.";
  static py::exception<ModelError> modelError(m, "ModelError", error.ptr());
  modelError.doc() =
      "A model file (URDF, muscles) that cannot be used; names file, element, reason.";
  static py::exception<InputFileError> inputError(m, "InputError", error.ptr());
  inputError.doc() = "Bad input in a scenario or data file: 'FILE:LINE: key 'a.b': reason'.";
  static py::exception<mj::SolutionError> solutionError(m, "SolutionError", error.ptr());
  solutionError.doc() = "A solution that cannot be replayed; names the file and the field.";
  static py::exception<SolverError> solverError(m, "SolverError", error.ptr());
  solverError.doc() = "The solver did not converge (the CLI's exit code 3).";
  static py::exception<mj::MujocoError> mujocoError(m, "MujocoError", error.ptr());
  mujocoError.doc() = "MuJoCo refused a model or failed.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ModelError& e) {
      PyErr_SetString(modelError.ptr(), e.what());
    } catch (const InputFileError& e) {
      PyErr_SetString(inputError.ptr(), e.what());
    } catch (const mj::SolutionError& e) {
      PyErr_SetString(solutionError.ptr(), e.what());
    } catch (const SolverError& e) {
      PyErr_SetString(solverError.ptr(), e.what());
    } catch (const mj::MujocoError& e) {
      PyErr_SetString(mujocoError.ptr(), (std::string("MuJoCo: ") + e.what()).c_str());
    } catch (const MuscleError& e) {
      PyErr_SetString(modelError.ptr(), e.what());
    } catch (const ContactError& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const mj::VideoError& e) {
      PyErr_SetString(error.ptr(), e.what());
    } catch (const mj::RenderError& e) {
      PyErr_SetString(error.ptr(), e.what());
    }
  });

  // ---- Model ------------------------------------------------------------------------------
  py::class_<Model, std::shared_ptr<Model>> model(m, "Model", R"doc(
A kinematic tree built from a URDF, constant once built. Every movable body has one revolute or
prismatic joint, so nq = nv; coordinates are in the order of `joint_names`. A floating base is
six virtual joints base_x, base_y, base_z (slides along world axes), base_yaw, base_pitch,
base_roll (hinges about z, y, x) above the root link.)doc");
  model
      .def_static(
          "from_urdf",
          [](const std::string& path, bool floating, const std::map<std::string, double>& locked,
             bool balance) {
            UrdfOptions o;
            o.floatingBase = floating;
            o.lockedJoints = locked;
            o.balanceInertia = balance;
            return std::make_shared<Model>(loadUrdf(path, o));
          },
          py::arg("path"), py::kw_only(), py::arg("floating_base") = false,
          py::arg("locked_joints") = std::map<std::string, double>{},
          py::arg("balance_inertia") = false, R"doc(
Reads a URDF file (as `colloco model FILE.urdf`).

floating_base: add the six-dof floating base above the root link.
locked_joints: {joint name: position [rad or m]}: joints held fixed (a reduced model).
balance_inertia: repair principal moments that violate A + B >= C (replaced by their mean).
Raises ModelError naming the file, element and reason.)doc")
      .def_static(
          "from_urdf_string",
          [](const std::string& xml, bool floating, const std::map<std::string, double>& locked,
             bool balance, const std::string& sourceName) {
            UrdfOptions o;
            o.floatingBase = floating;
            o.lockedJoints = locked;
            o.balanceInertia = balance;
            return std::make_shared<Model>(loadUrdfString(xml, o, sourceName));
          },
          py::arg("xml"), py::kw_only(), py::arg("floating_base") = false,
          py::arg("locked_joints") = std::map<std::string, double>{},
          py::arg("balance_inertia") = false, py::arg("source_name") = "<string>",
          "Same as from_urdf from a URDF document in memory; source_name is used in messages.")
      .def_readonly("name", &Model::name, "The URDF robot name.")
      .def_readonly("nq", &Model::nq, "Configuration dimension (= nv).")
      .def_readonly("nv", &Model::nv, "Velocity dimension: the number of joint coordinates.")
      .def_readonly("nbodies", &Model::nbodies, "Number of movable bodies (= nv).")
      .def_readonly("floating_base", &Model::floatingBase, "Whether the model has a floating base.")
      .def_readonly("joint_names", &Model::jointName, "Joint names in coordinate order.")
      .def_readonly("body_names", &Model::bodyName, "URDF link moved by each coordinate.")
      .def_readonly("parent", &Model::parent, "Parent body of each body (-1: the world).")
      .def_readonly("lower_limit", &Model::lowerLimit, "Lower position limits (-inf: none).")
      .def_readonly("upper_limit", &Model::upperLimit, "Upper position limits (+inf: none).")
      .def_readonly("velocity_limit", &Model::velocityLimit, "Velocity limits (+inf: none).")
      .def_readonly("effort_limit", &Model::effortLimit, "Effort limits [N m or N] (+inf: none).")
      .def_readonly("actuated", &Model::actuated, "False for the floating-base coordinates.")
      .def_readonly("damping", &Model::damping, "Viscous joint damping from the URDF.")
      .def_readonly("coulomb_friction", &Model::coulombFriction, "Coulomb joint friction.")
      .def_readonly("gravity", &Model::gravity, "Gravity in the world frame [m/s^2].")
      .def_readonly("source_file", &Model::sourceFile, "The file the model was read from.")
      .def_readonly("root_link", &Model::rootLink, "The URDF's root link.")
      .def_readonly("locked_joints", &Model::lockedJoints, "Joints held fixed: name -> position.")
      .def_property_readonly(
          "frame_names",
          [](const Model& mo) {
            std::vector<std::string> names;
            for (const auto& f : mo.frames) names.push_back(f.name);
            return names;
          },
          "Names of the frames: every URDF link, then added frames.")
      .def_property_readonly("total_mass", &Model::totalMass,
                             "Total mass of the movable bodies (plus the root link when floating).")
      .def(
          "joint_index",
          [](const Model& mo, const std::string& name) {
            const int i = mo.jointIndex(name);
            if (i < 0)
              throw py::key_error("unknown joint '" + name + "' (model " + mo.name +
                                  " has: " + joinNames(mo.jointName) + ")");
            return i;
          },
          py::arg("name"), "Coordinate index of a joint; KeyError for an unknown name.")
      .def(
          "frame_index",
          [](const Model& mo, const std::string& name) { return frameId(mo, py::str(name)); },
          py::arg("name"), "Index of a frame; KeyError for an unknown name.")
      .def(
          "__repr__",
          [](const Model& mo) {
            return "<colloco.Model '" + mo.name + "' nv=" + std::to_string(mo.nv) +
                   (mo.floatingBase ? " floating" : "") + ">";
          },
          "Name, nv and whether the base floats.");

  // ---- Data -------------------------------------------------------------------------------
  py::class_<PyData>(m, "Data", R"doc(
Workspace and results of the dynamics algorithms for one Model (create once, reuse; the
algorithms do not allocate). The array attributes are read-only views of the C++ storage,
overwritten by the next call; .copy() keeps a value.)doc")
      .def(py::init<const Model&>(), py::arg("model"), "Workspace sized for `model`.")
      .def_property_readonly(
          "qdd", [](PyData& d) { return resultView(d, d.data.qdd); },
          "aba: generalized accelerations (nv).")
      .def_property_readonly(
          "tau", [](PyData& d) { return resultView(d, d.data.tau); },
          "rnea: generalized forces (nv).")
      .def_property_readonly(
          "nle", [](PyData& d) { return resultView(d, d.data.nle); },
          "nonlinear_effects / gravity_forces: bias forces (nv).")
      .def_property_readonly(
          "M", [](PyData& d) { return resultView(d, d.data.M); },
          "crba: joint-space mass matrix (nv x nv).")
      .def_property_readonly(
          "com", [](PyData& d) { return resultView(d, d.data.com); },
          "center_of_mass: whole-model centre of mass, world frame (3).")
      .def_property_readonly(
          "mass", [](const PyData& d) { return d.data.mass; }, "center_of_mass: total mass.")
      .def_property_readonly(
          "dqdd_dq", [](PyData& d) { return resultView(d, d.ddata.dqdd_dq); },
          "aba_derivatives: dqdd/dq (nv x nv).")
      .def_property_readonly(
          "dqdd_dv", [](PyData& d) { return resultView(d, d.ddata.dqdd_dv); },
          "aba_derivatives: dqdd/dv (nv x nv).")
      .def_property_readonly(
          "dqdd_dtau", [](PyData& d) { return resultView(d, d.ddata.dqdd_dtau); },
          "aba_derivatives: dqdd/dtau = M^-1 (nv x nv).")
      .def_property_readonly(
          "dtau_dq", [](PyData& d) { return resultView(d, d.ddata.dtau_dq); },
          "rnea_derivatives (and aba_derivatives at a = qdd): dtau/dq (nv x nv).")
      .def_property_readonly(
          "dtau_dv", [](PyData& d) { return resultView(d, d.ddata.dtau_dv); },
          "rnea_derivatives (and aba_derivatives): dtau/dv (nv x nv).");

  // ---- dynamics ---------------------------------------------------------------------------
  m.def(
      "aba",
      [](const Model& mo, PyData& d, const Vec& q_, const Vec& v_, const Vec& tau_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        const auto v = mapVector(mo, v_, "v");
        const auto tau = mapVector(mo, tau_, "tau");
        aba(mo, d.data, q, v, tau);
        return resultView(d, d.data.qdd);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"), R"doc(
Forward dynamics by the articulated-body algorithm: qdd = M^-1 (tau - C v - g), each of dim nv.
Returns data.qdd (a read-only view).)doc");
  m.def(
      "rnea",
      [](const Model& mo, PyData& d, const Vec& q_, const Vec& v_, const Vec& a_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        const auto v = mapVector(mo, v_, "v");
        const auto a = mapVector(mo, a_, "a");
        rnea(mo, d.data, q, v, a);
        return resultView(d, d.data.tau);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), R"doc(
Inverse dynamics by recursive Newton-Euler: tau = M(q) a + C(q, v) v + g(q), each of dim nv.
Returns data.tau (a read-only view).)doc");
  m.def(
      "crba",
      [](const Model& mo, PyData& d, const Vec& q_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        crba(mo, d.data, q);
        return resultView(d, d.data.M);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), R"doc(
Joint-space mass matrix M(q) (nv x nv, both triangles) by the composite rigid-body algorithm.
Returns data.M (a read-only view).)doc");
  m.def(
      "nonlinear_effects",
      [](const Model& mo, PyData& d, const Vec& q_, const Vec& v_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        const auto v = mapVector(mo, v_, "v");
        nonLinearEffects(mo, d.data, q, v);
        return resultView(d, d.data.nle);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"),
      "Bias forces C(q, v) v + g(q) (nv). Returns data.nle (a read-only view).");
  m.def(
      "gravity_forces",
      [](const Model& mo, PyData& d, const Vec& q_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        gravityForces(mo, d.data, q);
        return resultView(d, d.data.nle);
      },
      py::arg("model"), py::arg("data"), py::arg("q"),
      "Gravity forces g(q) (nv). Returns data.nle (a read-only view).");
  m.def(
      "aba_derivatives",
      [](const Model& mo, PyData& d, const Vec& q_, const Vec& v_, const Vec& tau_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        const auto v = mapVector(mo, v_, "v");
        const auto tau = mapVector(mo, tau_, "tau");
        abaDerivatives(mo, d.data, d.ddata, q, v, tau);
        return py::make_tuple(resultView(d, d.ddata.dqdd_dq), resultView(d, d.ddata.dqdd_dv),
                              resultView(d, d.ddata.dqdd_dtau));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("tau"), R"doc(
Exact partial derivatives of forward dynamics (Carpentier & Mansard 2018): returns
(dqdd_dq, dqdd_dv, dqdd_dtau), each nv x nv, read-only views of the Data. Also fills data.qdd
(the accelerations) and data.M.)doc");
  m.def(
      "rnea_derivatives",
      [](const Model& mo, PyData& d, const Vec& q_, const Vec& v_, const Vec& a_) {
        checkData(mo, d);
        const auto q = mapVector(mo, q_, "q");
        const auto v = mapVector(mo, v_, "v");
        const auto a = mapVector(mo, a_, "a");
        rneaDerivatives(mo, d.data, d.ddata, q, v, a);
        return py::make_tuple(resultView(d, d.ddata.dtau_dq), resultView(d, d.ddata.dtau_dv),
                              resultView(d, d.data.M));
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v"), py::arg("a"), R"doc(
Exact partial derivatives of inverse dynamics: returns (dtau_dq, dtau_dv, dtau_da = M), each
nv x nv, read-only views of the Data. Also fills data.tau.)doc");

  // ---- kinematics -------------------------------------------------------------------------
  m.def(
      "forward_kinematics",
      [](const Model& mo, PyData& d, const ConstVec& q, std::optional<VecX> v,
         std::optional<VecX> a) {
        checkData(mo, d);
        checkVector(mo, q, "q");
        if (a && !v) throw py::value_error("a given without v");
        if (v) checkVector(mo, *v, "v");
        if (a) checkVector(mo, *a, "a");
        if (a) {
          forwardKinematics(mo, d.data, q, *v, *a);
        } else if (v) {
          forwardKinematics(mo, d.data, q, *v);
        } else {
          forwardKinematics(mo, d.data, q);
        }
        updateFramePlacements(mo, d.data);
      },
      py::arg("model"), py::arg("data"), py::arg("q"), py::arg("v") = py::none(),
      py::arg("a") = py::none(), R"doc(
Forward kinematics at q (and velocities v, accelerations a, all dim nv) into the Data, with the
frame placements. Needed before frame_placement, frame_velocity, frame_jacobian,
center_of_mass.)doc");
  m.def(
      "frame_placement",
      [](const Model& mo, const PyData& d, const py::object& frame) {
        checkData(mo, d);
        return homogeneous(framePlacement(mo, d.data, frameId(mo, frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), R"doc(
World pose of a frame (name or index) as a 4 x 4 homogeneous matrix [[R, p], [0, 1]]: R the
frame's axes in world coordinates, p its origin. Call forward_kinematics first.)doc");
  m.def(
      "frame_velocity",
      [](const Model& mo, const PyData& d, const py::object& frame) {
        checkData(mo, d);
        return Vec6(frameVelocity(mo, d.data, frameId(mo, frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), R"doc(
World-aligned velocity [omega; pdot] (6) of a frame's origin. forward_kinematics with v first.)doc");
  m.def(
      "frame_classical_acceleration",
      [](const Model& mo, const PyData& d, const py::object& frame) {
        checkData(mo, d);
        return Vec6(frameClassicalAcceleration(mo, d.data, frameId(mo, frame)));
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), R"doc(
World-aligned classical acceleration [omegadot; pddot] (6) of a frame's origin.
forward_kinematics with v and a first.)doc");
  m.def(
      "frame_jacobian",
      [](const Model& mo, const PyData& d, const py::object& frame) {
        checkData(mo, d);
        MatX J(6, mo.nv);
        frameJacobian(mo, d.data, frameId(mo, frame), J);
        return J;
      },
      py::arg("model"), py::arg("data"), py::arg("frame"), R"doc(
World-aligned Jacobian J (6 x nv) of a frame: [omega; pdot] = J v, angular rows first.
Call forward_kinematics first.)doc");
  m.def(
      "frame_point_jacobian",
      [](const Model& mo, const PyData& d, const py::object& frame) {
        checkData(mo, d);
        MatX J(3, mo.nv);
        framePointJacobian(mo, d.data, frameId(mo, frame), J);
        return J;
      },
      py::arg("model"), py::arg("data"), py::arg("frame"),
      "Linear rows of frame_jacobian: Jp (3 x nv), pdot = Jp v, world axes.");
  m.def(
      "center_of_mass",
      [](const Model& mo, PyData& d) {
        checkData(mo, d);
        centerOfMass(mo, d.data);
        return resultView(d, d.data.com);
      },
      py::arg("model"), py::arg("data"), R"doc(
Whole-model centre of mass (3, world frame) into data.com, total mass into data.mass. Call
forward_kinematics first. Returns data.com (a read-only view).)doc");
  m.def(
      "center_of_mass_jacobian",
      [](const Model& mo, PyData& d) {
        checkData(mo, d);
        MatX J(3, mo.nv);
        centerOfMassJacobian(mo, d.data, J);
        return J;
      },
      py::arg("model"), py::arg("data"),
      "Jacobian of the centre of mass Jcom (3 x nv), cdot = Jcom v. Call forward_kinematics "
      "first.");

  // ---- trajectories -----------------------------------------------------------------------
  py::class_<TrajectoryPhase>(m, "TrajectoryPhase", R"doc(
One phase of a trajectory: grid times, states (nx x N), state derivatives and controls (nu x N),
column j at times[j]. `states_by_name` / `controls_by_name` give each row as an array by name.)doc")
      .def_readonly("name", &TrajectoryPhase::name, "Phase name.")
      .def_readonly("start_time", &TrajectoryPhase::startTime, "Absolute start time [s].")
      .def_property_readonly(
          "times",
          [](const TrajectoryPhase& p) {
            return Eigen::Map<const VecX>(p.times.data(), static_cast<Eigen::Index>(p.times.size()))
                .eval();
          },
          "Absolute grid times [s] (N).")
      .def_readonly("states", &TrajectoryPhase::states,
                    "States x = [q; v; muscle calcium] (nx x N).")
      .def_readonly("state_derivatives", &TrajectoryPhase::stateDerivatives,
                    "f(t, x, u) at the grid points (nx x N).")
      .def_readonly("controls", &TrajectoryPhase::controls, "Controls (nu x N).")
      .def_readonly("state_names", &TrajectoryPhase::stateNames, "Names of the state rows.")
      .def_readonly("control_names", &TrajectoryPhase::controlNames, "Names of the control rows.")
      .def_readonly("contacts", &TrajectoryPhase::contacts, "Active contacts of the phase.")
      .def_property_readonly(
          "states_by_name",
          [](const TrajectoryPhase& p) { return rowsByName(p.states, p.stateNames, "x"); },
          "{state name: values at the grid points}.")
      .def_property_readonly(
          "controls_by_name",
          [](const TrajectoryPhase& p) { return rowsByName(p.controls, p.controlNames, "u"); },
          "{control name: values at the grid points}.")
      .def(
          "state",
          [](const TrajectoryPhase& p, double t) {
            VecX x(p.nx());
            p.state(t, x);
            return x;
          },
          py::arg("t"), "State at absolute time t (cubic Hermite, clamped to the phase).")
      .def(
          "control",
          [](const TrajectoryPhase& p, double t) {
            VecX u(p.nu());
            p.control(t, u);
            return u;
          },
          py::arg("t"), "Control at absolute time t (linear between grid points).");
  py::class_<Trajectory>(m, "Trajectory", "A multi-phase trajectory (the output of a solve).")
      .def_readonly("phases", &Trajectory::phases, "The phases in time order.")
      .def_readonly("parameters", &Trajectory::parameters, "Static parameters (np).")
      .def_readonly("converged", &Trajectory::converged, "Whether the solver converged.")
      .def_readonly("status", &Trajectory::status, "Solver status.")
      .def_property_readonly("start_time", &Trajectory::startTime, "Start time [s].")
      .def_property_readonly("end_time", &Trajectory::endTime, "End time [s].")
      .def("state", &Trajectory::state, py::arg("t"), "State at absolute time t.")
      .def("control", &Trajectory::control, py::arg("t"), "Control at absolute time t.")
      .def(
          "to_dict", [](const Trajectory& t) { return toPython(t.toJson()); },
          "The trajectory as the JSON structure of solution.json's \"trajectory\".")
      .def_static(
          "load", &Trajectory::load, py::arg("path"),
          "Reads a trajectory file (the JSON of Trajectory::save; not a solution document).");

  // ---- scenarios --------------------------------------------------------------------------
  py::class_<PyScenario, std::shared_ptr<PyScenario>>(m, "Scenario", R"doc(
A scenario file, read and checked, with its model loaded: what to optimize, how to replay it in
MuJoCo, what counts as a pass. Made by load_scenario().)doc")
      .def_property_readonly(
          "name", [](const PyScenario& s) { return s.scenario->name; }, "Scenario name.")
      .def_property_readonly(
          "file", [](const PyScenario& s) { return s.scenario->file; }, "The scenario file.")
      .def_property_readonly(
          "description", [](const PyScenario& s) { return s.scenario->description; },
          "Description from the file.")
      .def_property_readonly(
          "urdf", [](const PyScenario& s) { return s.scenario->urdf; }, "Resolved URDF path.")
      .def_property_readonly(
          "muscles", [](const PyScenario& s) { return s.scenario->muscles; },
          "Resolved muscle file path, empty for torque-driven models.")
      .def_property_readonly(
          "model",
          [](const PyScenario& s) { return std::const_pointer_cast<Model>(s.scenario->model); },
          "The Model the scenario is optimized on.")
      .def_property_readonly(
          "phase_names",
          [](const PyScenario& s) {
            std::vector<std::string> names;
            for (const auto& p : s.scenario->phases) names.push_back(p.name);
            return names;
          },
          "Names of the phases, in time order.")
      .def(
          "__repr__",
          [](const PyScenario& s) { return "<colloco.Scenario '" + s.scenario->name + "'>"; },
          "The scenario's name.");

  py::class_<PySolution, std::shared_ptr<PySolution>>(m, "Solution", R"doc(
The outcome of optimize(): the trajectory (last iterate, also when not converged), the solve's
report and the solution document that `colloco optimize` writes as solution.json.)doc")
      .def_property_readonly(
          "converged", [](const PySolution& s) { return s.solution.result.report.converged; },
          "Whether Ipopt converged (status optimal or acceptable).")
      .def_property_readonly(
          "status", [](const PySolution& s) { return s.solution.result.report.status; },
          "Ipopt status.")
      .def_property_readonly(
          "iterations", [](const PySolution& s) { return s.solution.result.report.iterations; },
          "Ipopt iterations (of the last solve).")
      .def_property_readonly(
          "objective", [](const PySolution& s) { return s.solution.result.report.objective; },
          "Objective value.")
      .def_property_readonly(
          "wall_seconds", [](const PySolution& s) { return s.solution.result.report.wallSeconds; },
          "Wall time of the last solve [s].")
      .def_property_readonly(
          "cpu_seconds", [](const PySolution& s) { return s.solution.result.report.cpuSeconds; },
          "CPU time of the last solve [s].")
      .def_property_readonly(
          "interval", [](const PySolution& s) { return s.interval; }, R"doc(
(start, end) of the solve in seconds of the monotonic clock (time.monotonic's on Linux).)doc")
      .def_property_readonly(
          "total_wall_seconds", [](const PySolution& s) { return s.solution.totalWallSeconds; },
          "Building the problem and all solves (mesh refinement rounds) [s].")
      .def_property_readonly(
          "nlp", [](const PySolution& s) { return sizesDict(s.solution.result.report.sizes); },
          "NLP sizes: variables, constraints, Jacobian non-zeros, grid points.")
      .def_property_readonly(
          "trajectory",
          [](py::object self) {
            return py::cast(self.cast<PySolution&>().solution.result.trajectory,
                            py::return_value_policy::reference_internal, self);
          },
          "The solved Trajectory.")
      .def_property_readonly(
          "document", [](const PySolution& s) { return toPython(s.document); },
          "The solution document (scenario, model, nlp, solve, phases, trajectory) as a dict.")
      .def(
          "save",
          [](const PySolution& s, const std::string& path) {
            py::gil_scoped_release release;
            writeSolution(s.document, path);
          },
          py::arg("path"), R"doc(
Writes the solution document to `path` atomically, with its paths relative to the file's folder,
as `colloco optimize` writes solution.json.)doc");

  py::class_<PyReport, std::shared_ptr<PyReport>>(m, "Report", R"doc(
A solution replayed in MuJoCo under the scenario's controller and judged against its
`validation` thresholds: report.json of `colloco run` as a dict, and the replay's samples.)doc")
      .def_property_readonly(
          "passed", [](const PyReport& r) { return r.replay.passed; },
          "Whether every validation check passed (True without a validation map).")
      .def_property_readonly(
          "report", [](const PyReport& r) { return toPython(r.replay.replay.report); },
          "The whole report (scenario, model, nlp, solve, replay, validation) as a dict.")
      .def_property_readonly(
          "metrics", [](const PyReport& r) { return toPython(r.replay.replay.report["replay"]); },
          "The replay's metrics (report['replay']).")
      .def_property_readonly(
          "checks",
          [](const PyReport& r) {
            return toPython(r.replay.replay.report["validation"]["checks"]);
          },
          "The validation checks: [{name, value, limit, passed}].")
      .def_property_readonly(
          "out_dir", [](const PyReport& r) { return r.outDir; },
          "Folder with solution.json, report.json, timeseries.csv and model.xml.")
      .def_property_readonly(
          "interval", [](const PyReport& r) { return r.interval; }, R"doc(
(start, end) of the MuJoCo replay in seconds of the monotonic clock (time.monotonic's on
Linux).)doc")
      .def_property_readonly(
          "mjcf", [](const PyReport& r) { return r.replay.replay.mjcf; },
          "The MJCF model the replay ran on.")
      .def_property_readonly(
          "samples",
          [](const PyReport& r) {
            const auto& samples = r.replay.replay.result.samples;
            const Model& mo = *r.replay.input.model;
            const Eigen::Index n = static_cast<Eigen::Index>(samples.size());
            VecX t(n);
            MatX q(n, mo.nv), qPlan(n, mo.nv), v(n, mo.nv), tau(n, mo.nv);
            for (Eigen::Index k = 0; k < n; ++k) {
              t[k] = samples[k].t;
              q.row(k) = samples[k].q.transpose();
              qPlan.row(k) = samples[k].qPlan.transpose();
              v.row(k) = samples[k].v.transpose();
              tau.row(k) = samples[k].tauApplied.transpose();
            }
            py::dict d;
            d["t"] = t;
            d["joints"] = mo.jointName;
            d["q"] = q;
            d["q_plan"] = qPlan;
            d["v"] = v;
            d["tau"] = tau;
            return d;
          },
          R"doc(
The replay at every control instant: {"t": (n,), "joints": names, "q", "q_plan", "v", "tau":
(n, nv), columns in `joints` order; q, v MuJoCo's, tau the applied torques}.)doc")
      .def(
          "render_video",
          [](const PyReport& r, const std::string& path) {
            const run::RenderSettings render =
                run::renderSettings(r.scenario->run.render, r.scenario->run.file);
            py::gil_scoped_release release;
            auto mjm = mj::loadXmlString(r.replay.replay.mjcf, "model.xml");
            const auto frames = run::videoFrames(r.replay, render.fps / render.speed);
            return mj::writeReplayVideo(
                path, *r.replay.input.model, mjm.get(), frames,
                run::videoOptions(render, !r.replay.replay.result.metrics.feet.empty()));
          },
          py::arg("path"), R"doc(
Renders the replay (MuJoCo offscreen, the plan as a ghost) to an MP4 file with the scenario's
`render` settings, as `colloco run` writes video.mp4. Returns the number of frames.)doc");

  m.def(
      "load_scenario",
      [](const std::string& path) {
        auto s = std::make_shared<PyScenario>();
        py::gil_scoped_release release;
        s->scenario = std::make_shared<const scenario::Scenario>(scenario::loadScenario(path));
        s->run = run::runScenarioOf(*s->scenario);
        return s;
      },
      py::arg("path"), R"doc(
Reads and checks a scenario file and loads its model. Raises InputError
('FILE:LINE: key ...: reason') or ModelError, as `colloco run` reports them.)doc");
  m.def(
      "optimize",
      [](const std::shared_ptr<PyScenario>& sc, int grid, bool releaseGil) {
        if (grid != 0 && grid < 2) throw py::value_error("grid: a grid needs at least 2 points");
        auto sol = std::make_shared<PySolution>();
        sol->scenario = sc->scenario;
        solveInto(*sol, *sc->scenario, grid, releaseGil);
        return sol;
      },
      py::arg("scenario"), py::arg("grid") = 0, py::kw_only(), py::arg("release_gil") = true,
      R"doc(
Builds and solves the scenario's optimal control problem (with mesh refinement when the file
asks for it), as `colloco optimize`; grid > 0 overrides every phase's grid points. Releases the
GIL (release_gil=False keeps it, only to measure the difference). Returns a Solution, also when
Ipopt did not converge (check .converged).)doc");
  m.def(
      "replay",
      [](const std::shared_ptr<PyScenario>& sc, const PySolution& sol, const std::string& outDir,
         bool releaseGil) { return replayInto(sc, sol, outDir, releaseGil); },
      py::arg("scenario"), py::arg("solution"), py::arg("out_dir") = "", py::kw_only(),
      py::arg("release_gil") = true, R"doc(
Replays a solution in MuJoCo with the scenario's `replay` settings and validates it, as
`colloco run --no-render` does: writes out_dir/solution.json, report.json, timeseries.csv and
model.xml (out_dir defaults to renders/<scenario name>). Releases the GIL (release_gil=False
keeps it, only to measure the difference). Raises SolverError
when the solution did not converge (report.json then holds the solve only).)doc");
  m.def(
      "robustness",
      [](const std::shared_ptr<PyScenario>& sc, const std::string& solution, int samples,
         long long seed, int threads, bool margins, int longHorizon) {
        if (!sc->run.robustness || sc->run.robustness.IsNull())
          throw py::value_error(sc->run.file + ": the scenario has no `robustness` map");
        const run::RobustnessSpec spec = run::robustnessSpec(sc->run.robustness, sc->run.file);
        run::SweepOptions o;
        o.samples = samples;
        o.seed = seed;
        o.threads = threads;
        o.noMargins = !margins;
        o.longHorizonCycles = longHorizon;
        nlohmann::json summary;
        {
          py::gil_scoped_release release;
          summary = run::summarizeRobustness(run::robustnessSweep(sc->run, solution, spec, o));
        }
        return toPython(summary);
      },
      py::arg("scenario"), py::arg("solution"), py::kw_only(), py::arg("samples") = -1,
      py::arg("seed") = -1, py::arg("threads") = 0, py::arg("margins") = true,
      py::arg("long_horizon") = -1, R"doc(
The scenario's robustness sweep of a saved solution (a solution.json path), as
`colloco robustness`: seeded perturbed MuJoCo replays judged by the scenario's checks. samples,
seed and long_horizon (cycles; 0: none) override the scenario's when >= 0; threads = 0 uses
every core (the result is the same for any thread count); margins=False skips the one-at-a-time
margins. Returns robustness.json's content as a dict (pass_rate, wilson_95, metrics, failures,
sensitivity, margins, breaks_first, long_horizon, sample_results) and writes nothing. Releases
the GIL.)doc");
  m.def(
      "run",
      [](const std::string& path, const std::string& outDir, int grid, bool render) {
        auto sc = std::make_shared<PyScenario>();
        auto sol = std::make_shared<PySolution>();
        {
          py::gil_scoped_release release;
          sc->scenario = std::make_shared<const scenario::Scenario>(scenario::loadScenario(path));
          sc->run = run::runScenarioOf(*sc->scenario);
          sol->scenario = sc->scenario;
        }
        if (grid != 0 && grid < 2) throw py::value_error("grid: a grid needs at least 2 points");
        solveInto(*sol, *sc->scenario, grid, true);
        std::shared_ptr<PyReport> report = replayInto(sc, *sol, outDir);
        if (render && run::renderSettings(sc->run.render, sc->run.file).enabled) {
          const run::RenderSettings rs = run::renderSettings(sc->run.render, sc->run.file);
          py::gil_scoped_release release;
          auto mjm = mj::loadXmlString(report->replay.replay.mjcf, "model.xml");
          const auto frames = run::videoFrames(report->replay, rs.fps / rs.speed);
          mj::writeReplayVideo(
              (std::filesystem::path(report->outDir) / "video.mp4").string(),
              *report->replay.input.model, mjm.get(), frames,
              run::videoOptions(rs, !report->replay.replay.result.metrics.feet.empty()));
        }
        return py::make_tuple(sol, report);
      },
      py::arg("path"), py::arg("out_dir") = "", py::arg("grid") = 0, py::arg("render") = false,
      R"doc(
Loads, optimizes, replays and validates a scenario file, as `colloco run` (render=True also
writes out_dir/video.mp4; the filmstrip, figures and report.html are the CLI's). Returns
(Solution, Report); Report.passed is the validation result. Releases the GIL.)doc");
  m.def("keep_freed_memory_for_reuse", &keepFreedMemoryForReuse, R"doc(
Process-wide glibc allocator setting the `colloco` CLI makes: keep freed memory in the heap
(faster repeated small solves). Call once, early.)doc");
}
