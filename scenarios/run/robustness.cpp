#include "colloco/run/robustness.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <map>
#include <mutex>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "colloco/report/figures.hpp"
#include "colloco/util/file_io.hpp"

namespace colloco::run {

namespace {

using json = nlohmann::json;

constexpr double kPi = 3.14159265358979323846;

struct FactorInfo {
  const char* name;
  FactorKind kind;
  double nominal;  ///< for factors without a nominal in the replay settings
  double domainLower, domainUpper;
  bool exclusiveLower;  ///< the domain's lower end itself is not allowed (scales)
};

const std::vector<FactorInfo>& factorTable() {
  static const std::vector<FactorInfo> table = {
      {"mass", FactorKind::Mass, 1.0, 0.0, HUGE_VAL, true},
      {"inertia", FactorKind::Inertia, 1.0, 0.0, HUGE_VAL, true},
      {"com_offset", FactorKind::ComOffset, 0.0, 0.0, HUGE_VAL, false},
      {"payload", FactorKind::Payload, 0.0, 0.0, HUGE_VAL, false},
      {"friction", FactorKind::Friction, 1.0, 0.0, HUGE_VAL, true},
      {"contact_stiffness", FactorKind::ContactStiffness, 1.0, 0.0, HUGE_VAL, true},
      {"contact_damping", FactorKind::ContactDamping, 1.0, 0.0, HUGE_VAL, true},
      {"kp", FactorKind::Kp, 1.0, 0.0, HUGE_VAL, false},
      {"kd", FactorKind::Kd, 1.0, 0.0, HUGE_VAL, false},
      {"latency", FactorKind::Latency, 0.0, 0.0, HUGE_VAL, false},
      {"command_latency", FactorKind::CommandLatency, 0.0, 0.0, HUGE_VAL, false},
      {"position_noise", FactorKind::PositionNoise, 0.0, 0.0, HUGE_VAL, false},
      {"velocity_noise", FactorKind::VelocityNoise, 0.0, 0.0, HUGE_VAL, false},
      {"initial_position", FactorKind::InitialPosition, 0.0, -HUGE_VAL, HUGE_VAL, false},
      {"initial_angle", FactorKind::InitialAngle, 0.0, -HUGE_VAL, HUGE_VAL, false},
      {"initial_base_angle", FactorKind::InitialBaseAngle, 0.0, -HUGE_VAL, HUGE_VAL, false},
      {"initial_velocity", FactorKind::InitialVelocity, 0.0, -HUGE_VAL, HUGE_VAL, false},
      {"push", FactorKind::Push, 0.0, 0.0, HUGE_VAL, false},
      {"terrain", FactorKind::Terrain, 0.0, 0.0, HUGE_VAL, false},
  };
  return table;
}

std::string factorNames() {
  std::string s;
  for (const auto& f : factorTable()) s += (s.empty() ? "" : ", ") + std::string(f.name);
  return s;
}

// The random numbers of job j of a sweep seeded with `seed` (splitmix64 of both).
std::mt19937_64 jobGenerator(unsigned seed, long long job) {
  uint64_t z =
      (static_cast<uint64_t>(seed) << 32) ^ static_cast<uint64_t>(job + 1) ^ 0x9e3779b97f4a7c15ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return std::mt19937_64(z);
}

// Uniform in [0, 1) from 53 random bits: the same on every standard library.
double unit(std::mt19937_64& g) {
  return static_cast<double>(g() >> 11) * 0x1.0p-53;
}

// Standard normal by Box–Muller from unit(): portable, unlike std::normal_distribution.
double gaussian(std::mt19937_64& g) {
  const double u1 = 1.0 - unit(g), u2 = unit(g);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * kPi * u2);
}

double draw(const Distribution& d, std::mt19937_64& g) {
  return d.kind == Distribution::Kind::Uniform ? d.a + (d.b - d.a) * unit(g)
                                               : d.a + d.b * gaussian(g);
}

uint64_t fnv1a(const std::string& s, uint64_t h = 1469598103934665603ULL) {
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ULL;
  return h;
}

std::string hex(uint64_t h) {
  char buf[17];
  std::snprintf(buf, sizeof(buf), "%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string yamlText(const YAML::Node& n) {
  if (!n || n.IsNull()) return "~";
  YAML::Emitter e;
  e << n;
  return e.c_str();
}

// The values a job gives to the factors: per factor, one value per element (links for mass,
// inertia and centre-of-mass offsets; coordinates for initial errors; one for the others), and
// the directions random factors need.
struct FactorValues {
  std::vector<std::vector<double>> values;    ///< per spec factor
  std::vector<std::vector<Vec3>> directions;  ///< per factor (com offsets: per link)
  double pushHeading = 0.0, pushTimeFraction = 0.5;
  unsigned noiseSeed = 1;    ///< of the sensor noise
  uint64_t terrainSeed = 1;  ///< of the floor's heights
  /// The factor's value as one number (sensitivity, figures): the mean of per-link scales and
  /// offsets, the RMS of per-coordinate errors, the value of the others.
  std::vector<double> scalar;
};

Vec3 randomDirection(std::mt19937_64& g) {
  for (;;) {
    const Vec3 v(2 * unit(g) - 1, 2 * unit(g) - 1, 2 * unit(g) - 1);
    const double n = v.norm();
    if (n > 1e-3 && n <= 1.0) return v / n;
  }
}

// What a perturbation needs of the model and the replay, fixed for the sweep.
struct SweepContext {
  const Model* model = nullptr;
  std::vector<int> massBodies;  ///< mjModel bodies with mass (filled from the nominal replay)
  int nbody = 0;
  /// native coordinates of each initial error: base translations (and prismatic joints),
  /// revolute joints, base yaw, pitch and roll
  std::vector<int> positionCoords, angleCoords, baseAngleCoords;
  std::string baseBody;  ///< MuJoCo body pushed (floating base)
  int baseBodyId = -1;
  double timestep = 0.001;
  int terrainCells = 0;  ///< > 0: the floor is a height field (a terrain factor)
  double terrainHalfSize = 0.0, terrainMaxHeight = 0.0;  ///< [m]
};

bool perLink(FactorKind k) {
  return k == FactorKind::Mass || k == FactorKind::Inertia || k == FactorKind::ComOffset;
}

int elementCount(const SweepContext& c, FactorKind k) {
  if (perLink(k)) return static_cast<int>(c.massBodies.size());
  if (k == FactorKind::InitialPosition) return static_cast<int>(c.positionCoords.size());
  if (k == FactorKind::InitialAngle) return static_cast<int>(c.angleCoords.size());
  if (k == FactorKind::InitialBaseAngle) return static_cast<int>(c.baseAngleCoords.size());
  if (k == FactorKind::InitialVelocity) return c.model->nv;
  return 1;
}

bool signedCoordinates(FactorKind k) {
  return k == FactorKind::InitialPosition || k == FactorKind::InitialAngle ||
         k == FactorKind::InitialBaseAngle || k == FactorKind::InitialVelocity;
}

double scalarOf(FactorKind k, const std::vector<double>& v) {
  if (v.empty()) return 0.0;
  if (signedCoordinates(k)) {
    double sq = 0;
    for (double x : v) sq += x * x;
    return std::sqrt(sq / v.size());
  }
  return std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// A sample: every factor drawn from its distribution, element by element.
FactorValues sampleValues(const RobustnessSpec& spec, const SweepContext& c, long long job) {
  std::mt19937_64 g = jobGenerator(spec.seed, job);
  FactorValues fv;
  fv.noiseSeed = static_cast<unsigned>(g() >> 33);
  fv.terrainSeed = g();
  for (const FactorSpec& f : spec.factors) {
    std::vector<double> v(static_cast<size_t>(elementCount(c, f.kind)));
    for (double& x : v) x = std::clamp(draw(f.distribution, g), f.domainLower, f.domainUpper);
    std::vector<Vec3> dirs;
    if (f.kind == FactorKind::ComOffset)
      for (size_t i = 0; i < v.size(); ++i) dirs.push_back(randomDirection(g));
    if (f.kind == FactorKind::Push) {
      fv.pushHeading = 2 * kPi * unit(g);
      fv.pushTimeFraction = 0.1 + 0.8 * unit(g);
    }
    fv.scalar.push_back(scalarOf(f.kind, v));
    fv.values.push_back(std::move(v));
    fv.directions.push_back(std::move(dirs));
  }
  return fv;
}

// Every factor at its nominal value except factor `which` at `value` (every element); random
// directions from the job's generator, pushes sideways (+y) at the middle of the replay.
FactorValues oneFactorValues(const RobustnessSpec& spec, const SweepContext& c, long long job,
                             int which, double value) {
  std::mt19937_64 g = jobGenerator(spec.seed, job);
  FactorValues fv;
  fv.noiseSeed = static_cast<unsigned>(g() >> 33);
  fv.terrainSeed = g();
  for (size_t k = 0; k < spec.factors.size(); ++k) {
    const FactorSpec& f = spec.factors[k];
    const double x = static_cast<int>(k) == which ? value : f.nominal;
    std::vector<double> v(static_cast<size_t>(elementCount(c, f.kind)), x);
    std::vector<Vec3> dirs;
    if (f.kind == FactorKind::ComOffset)
      for (size_t i = 0; i < v.size(); ++i) dirs.push_back(randomDirection(g));
    fv.scalar.push_back(x);
    fv.values.push_back(std::move(v));
    fv.directions.push_back(std::move(dirs));
  }
  fv.pushHeading = 0.5 * kPi;
  fv.pushTimeFraction = 0.5;
  return fv;
}

// Applies the values to the compiled plant and the replay options.
void applyValues(const RobustnessSpec& spec, const SweepContext& c, const FactorValues& fv,
                 mjModel& m, mj::ReplayOptions& ro) {
  const int nv = c.model->nv;
  for (size_t k = 0; k < spec.factors.size(); ++k) {
    const FactorSpec& f = spec.factors[k];
    const std::vector<double>& v = fv.values[k];
    switch (f.kind) {
      case FactorKind::Mass:
        for (size_t i = 0; i < c.massBodies.size(); ++i) {
          const int b = c.massBodies[i];
          m.body_mass[b] *= v[i];
          for (int a = 0; a < 3; ++a) m.body_inertia[3 * b + a] *= v[i];
        }
        break;
      case FactorKind::Inertia:
        for (size_t i = 0; i < c.massBodies.size(); ++i)
          for (int a = 0; a < 3; ++a) m.body_inertia[3 * c.massBodies[i] + a] *= v[i];
        break;
      case FactorKind::ComOffset:
        for (size_t i = 0; i < c.massBodies.size(); ++i) {
          const int b = c.massBodies[i];
          // body_ipos is in the body frame; the offset direction is random in it
          for (int a = 0; a < 3; ++a) m.body_ipos[3 * b + a] += v[i] * fv.directions[k][i][a];
        }
        break;
      case FactorKind::Payload:
        if (c.baseBodyId >= 0) m.body_mass[c.baseBodyId] += v[0];
        break;
      case FactorKind::Friction:
        for (int g = 0; g < m.ngeom; ++g) m.geom_friction[3 * g] = v[0];
        break;
      case FactorKind::ContactStiffness:
        for (int g = 0; g < m.ngeom; ++g)
          if (m.geom_solref[mjNREF * g] > 0) m.geom_solref[mjNREF * g] /= std::sqrt(v[0]);
        break;
      case FactorKind::ContactDamping:
        for (int g = 0; g < m.ngeom; ++g)
          if (m.geom_solref[mjNREF * g] > 0) m.geom_solref[mjNREF * g + 1] *= v[0];
        break;
      case FactorKind::Kp:
        ro.kp *= v[0];
        break;
      case FactorKind::Kd:
        ro.kd *= v[0];
        break;
      case FactorKind::Latency:
        ro.latency = std::round(v[0] / c.timestep) * c.timestep;
        break;
      case FactorKind::CommandLatency:
        ro.commandLatency = v[0];
        break;
      case FactorKind::PositionNoise:
        ro.positionNoise = v[0];
        break;
      case FactorKind::VelocityNoise:
        ro.velocityNoise = v[0];
        break;
      case FactorKind::InitialPosition:
      case FactorKind::InitialAngle:
      case FactorKind::InitialBaseAngle:
      case FactorKind::InitialVelocity: {
        VecX& o = f.kind == FactorKind::InitialVelocity ? ro.initialVelocityOffset
                                                        : ro.initialPositionOffset;
        if (o.size() != nv) o = VecX::Zero(nv);
        if (f.kind == FactorKind::InitialVelocity) {
          for (int i = 0; i < nv; ++i) o[i] += v[static_cast<size_t>(i)];
        } else {
          const auto& coords = f.kind == FactorKind::InitialPosition ? c.positionCoords
                               : f.kind == FactorKind::InitialAngle  ? c.angleCoords
                                                                     : c.baseAngleCoords;
          for (size_t i = 0; i < coords.size(); ++i) o[coords[i]] += v[i];
        }
        break;
      }
      case FactorKind::Terrain:
        if (m.nhfielddata > 0 && v[0] > 0.0) {
          // each point's height: seeded Gaussian noise of std v[0], within the data's range
          std::mt19937_64 g(fv.terrainSeed);
          for (int i = 0; i < m.nhfielddata; ++i)
            m.hfield_data[i] = static_cast<float>(
                std::clamp(0.5 + v[0] * gaussian(g) / c.terrainMaxHeight, 0.0, 1.0));
        }
        break;
      case FactorKind::Push:
        if (v[0] > 0.0) {
          mj::Push p;
          p.body = c.baseBody;
          p.duration = spec.pushDuration;
          p.time = ro.startTime + fv.pushTimeFraction * std::max(0.0, ro.duration - p.duration);
          p.force = v[0] * Vec3(std::cos(fv.pushHeading), std::sin(fv.pushHeading), 0.0);
          ro.pushes.push_back(p);
        }
        break;
    }
  }
  // sensor noise differs from sample to sample
  ro.seed = fv.noiseSeed;
}

// The validation that judges samples: `checks` of the scenario's (or the recommended) map.
YAML::Node judgedValidation(const YAML::Node& validation, const RobustnessSpec& spec,
                            const json& replayReport) {
  const YAML::Node full =
      validation && !validation.IsNull() ? validation : recommendedValidation(replayReport);
  YAML::Node out;
  for (const auto& kv : full) {
    const std::string name = kv.first.as<std::string>();
    const bool chosen =
        spec.checks.empty()
            ? name != "support_force_ratio" && name != "friction_ratio"
            : std::find(spec.checks.begin(), spec.checks.end(), name) != spec.checks.end();
    if (chosen) out[name] = kv.second;
  }
  return out;
}

struct Job {
  enum class Kind { Nominal, Sample, Margin, LongHorizon } kind;
  int index = 0;      ///< sample index
  int factor = -1;    ///< margin: spec factor
  int direction = 0;  ///< margin: −1 down, +1 up
  double end = 0.0;   ///< margin: the far end of the search
};

// Shared, read-only during the sweep.
struct Sweep {
  const RunScenario* scenario = nullptr;
  RobustnessSpec spec;
  mj::SolutionReplayInput input;
  SweepContext context;
  std::vector<Job> jobs;
  int cycles = 0;  ///< the replay's cycles
};

// What one thread owns: copies of a yaml-cpp node share one node and its memory, which reads
// through YamlNode and map lookups modify, so every thread works on its own clones of the replay
// and validation maps.
struct Worker {
  mj::SolutionReplayInput input;
  YAML::Node validation;
};

// One replay with the given values; returns the replay object and the verdict of the judged
// checks (or of all checks, `allChecks`).
struct Outcome {
  bool passed = false;
  json replay, validation;
  double fellAt = -1;
  std::vector<std::string> failed;
};

Outcome judge(const Sweep& s, const Worker& w, const json& replay, double fellAt, bool allChecks) {
  Outcome out;
  out.replay = replay;
  out.fellAt = fellAt;
  const YAML::Node checks =
      allChecks
          ? (w.validation && !w.validation.IsNull() ? w.validation : recommendedValidation(replay))
          : judgedValidation(w.validation, s.spec, replay);
  out.validation = validateReplay(replay, YamlNode(checks, s.scenario->file, "validation"));
  out.passed = out.validation["passed"].get<bool>();
  for (const auto& c : out.validation["checks"])
    if (!c["passed"].get<bool>()) out.failed.push_back(c["name"].get<std::string>());
  return out;
}

mj::SolutionReplay replayOnce(const Sweep& s, const mj::SolutionReplayInput& input,
                              const FactorValues* fv, int cycles) {
  mj::SolutionReplayOptions o;
  o.compareOpenLoop = false;
  o.recordTimeseries = false;
  o.cycles = cycles;
  o.terrainCells = s.context.terrainCells;
  o.terrainHalfSize = s.context.terrainHalfSize;
  o.terrainMaxHeight = s.context.terrainMaxHeight;
  if (fv)
    o.perturb = [&](mjModel& m, mj::ReplayOptions& ro) {
      applyValues(s.spec, s.context, *fv, m, ro);
    };
  return mj::replaySolution(input, o);
}

Outcome replayWith(const Sweep& s, const Worker& w, const FactorValues* fv, bool allChecks,
                   int cycles) {
  const mj::SolutionReplay r = replayOnce(s, w.input, fv, cycles);
  return judge(s, w, r.report["replay"], r.result.metrics.fellAt, allChecks);
}

// A sample's factor values by name (FactorValues::scalar).
json factorsJson(const RobustnessSpec& spec, const FactorValues& fv) {
  json factors = json::object();
  for (size_t k = 0; k < spec.factors.size(); ++k) factors[spec.factors[k].name] = fv.scalar[k];
  return factors;
}

json checkValues(const Outcome& o) {
  json m = json::object();
  for (const auto& c : o.validation["checks"]) m[c["name"].get<std::string>()] = c["value"];
  return m;
}

// From when on a failed check's running value stays beyond its limit [s] (NaN: not a check
// whose value builds up over the samples). The running value at a sample is the check's value
// over the samples up to it: the RMS or maximum of the joint, base position, base height and base
// orientation errors; the relative error of the base's forward travel since the first sample
// (the forward speed error, since both travels take the same time); the fraction of samples
// whose contact state agrees with the plan's, averaged over the feet; at the end of each cycle of
// `period` (0: not periodic), the mean of the completed cycles' forward speed errors. At the last
// sample each equals the value the check judged.
double failingFrom(const Model& model, const mj::ReplayResult& result, const json& check,
                   double period) {
  const std::string name = check["name"].get<std::string>();
  const json& limit = check["limit"];
  const bool isMin = limit.contains("min") && !limit.contains("max");
  if (!limit.contains("max") && !isMin) return std::nan("");
  const double bound = limit[isMin ? "min" : "max"].get<double>();
  const bool joint = name == "joint_rms_rad" || name == "joint_max_rad";
  const bool rms = name == "joint_rms_rad" || name == "base_orientation_rms_rad" ||
                   name == "base_height_rms_m" || name == "base_position_rms_m";
  const bool speed = name == "forward_speed_error_relative";
  const bool agreement = name == "contact_agreement";
  const bool cycleSpeed = name == "forward_speed_error_cycle_mean_relative";
  if (!(rms || joint || speed || agreement || cycleSpeed) || isMin != agreement)
    return std::nan("");
  if (cycleSpeed && !(period > 0)) return std::nan("");
  if (!joint && !agreement && !model.floatingBase) return std::nan("");
  if (result.samples.empty()) return std::nan("");
  const mj::ReplaySample& first = result.samples.front();
  double sum = 0.0, worst = 0.0, from = std::nan("");
  long count = 0;
  const mj::ReplaySample* cycleStart = &first;
  for (const auto& smp : result.samples) {
    double value = 0.0;
    if (cycleSpeed) {
      if (smp.t - cycleStart->t < period - 1e-9) continue;
      const double planned = smp.qPlan[0] - cycleStart->qPlan[0];
      const double travelled = smp.q[0] - cycleStart->q[0];
      cycleStart = &smp;
      if (planned == 0.0) continue;
      sum += std::abs(travelled - planned) / std::abs(planned);
      ++count;
      value = sum / static_cast<double>(count);
    } else if (joint) {
      for (int i = 0; i < model.nv; ++i) {
        if (!model.actuated[i]) continue;
        const double e = smp.qPlan[i] - smp.q[i];
        sum += e * e;
        worst = std::max(worst, std::abs(e));
        ++count;
      }
      value = name == "joint_max_rad" ? worst : std::sqrt(sum / std::max(count, 1L));
    } else if (speed) {
      const double planned = smp.qPlan[0] - first.qPlan[0];
      if (planned == 0.0) continue;
      value = std::abs(smp.q[0] - first.q[0] - planned) / std::abs(planned);
    } else if (agreement) {
      const size_t feet = smp.footContact.size();
      if (feet == 0 || smp.footPlanned.size() != feet) return std::nan("");
      for (size_t f = 0; f < feet; ++f) sum += smp.footContact[f] == smp.footPlanned[f];
      ++count;
      value = sum / (static_cast<double>(count) * static_cast<double>(feet));
    } else {
      const double e =
          name == "base_orientation_rms_rad" ? mj::baseOrientationError(smp.qPlan, smp.q)
          : name == "base_height_rms_m"      ? smp.qPlan[2] - smp.q[2]
                                             : (smp.qPlan.head<3>() - smp.q.head<3>()).norm();
      sum += e * e;
      ++count;
      value = std::sqrt(sum / count);
    }
    if (isMin ? value < bound : value > bound) {
      if (std::isnan(from)) from = smp.t;
    } else {
      from = std::nan("");
    }
  }
  return from;
}

// The check that failed first and when: a fall at its time, else the failed check whose running
// value left its limit for good earliest (failingFrom), else the first failed check in the
// validation's order, without a time.
json firstFailure(const Outcome& o, const Model& model, const mj::ReplayResult* result) {
  if (o.passed) return nullptr;
  if (o.replay.value("fell", false) && o.fellAt >= 0)
    return {{"check", "fell"}, {"time_s", o.fellAt}};
  std::string first = o.failed.empty() ? "" : o.failed.front();
  double when = HUGE_VAL;
  if (result)
    for (const auto& c : o.validation["checks"]) {
      if (c["passed"].get<bool>()) continue;
      const double period =
          o.replay.value("periodic", false) ? o.replay.value("period_s", 0.0) : 0.0;
      const double t = failingFrom(model, *result, c, period);
      if (!std::isnan(t) && t < when) {
        when = t;
        first = c["name"].get<std::string>();
      }
    }
  return {{"check", first}, {"time_s", std::isfinite(when) ? json(when) : json(nullptr)}};
}

json runJob(const Sweep& s, const Worker& w, int j) {
  const Job& job = s.jobs[static_cast<size_t>(j)];
  json r;
  r["job"] = j;
  switch (job.kind) {
    case Job::Kind::Nominal: {
      const mj::SolutionReplay rep = replayOnce(s, w.input, nullptr, 0);
      const Outcome o = judge(s, w, rep.report["replay"], rep.result.metrics.fellAt, true);
      const Outcome judged = judge(s, w, rep.report["replay"], rep.result.metrics.fellAt, false);
      r["kind"] = "nominal";
      r["passed"] = o.passed;
      r["failed_checks"] = o.failed;
      r["metrics"] = checkValues(o);
      r["checks"] = o.validation["checks"];
      r["passed_judged_checks"] = judged.passed;
      break;
    }
    case Job::Kind::Sample: {
      const FactorValues fv = sampleValues(s.spec, s.context, j);
      const mj::SolutionReplay rep = replayOnce(s, w.input, &fv, 0);
      const Outcome o = judge(s, w, rep.report["replay"], rep.result.metrics.fellAt, false);
      r["kind"] = "sample";
      r["index"] = job.index;
      r["factors"] = factorsJson(s.spec, fv);
      r["passed"] = o.passed;
      r["failed_checks"] = o.failed;
      r["first_failure"] = firstFailure(o, *s.context.model, &rep.result);
      r["metrics"] = checkValues(o);
      break;
    }
    case Job::Kind::Margin: {
      const FactorSpec& f = s.spec.factors[static_cast<size_t>(job.factor)];
      const auto passes = [&](double x, std::string& failedCheck) {
        const FactorValues fv = oneFactorValues(s.spec, s.context, j, job.factor, x);
        const Outcome o = replayWith(s, w, &fv, false, 0);
        if (!o.passed)
          failedCheck = firstFailure(o, *s.context.model, nullptr)["check"].get<std::string>();
        return o.passed;
      };
      std::string failedCheck, check;
      double good = f.nominal, bad = job.end;
      bool bracketed = !passes(job.end, failedCheck);
      if (!bracketed) {
        good = job.end;
      } else {
        for (int it = 0; it < s.spec.bisections; ++it) {
          const double mid = 0.5 * (good + bad);
          if (passes(mid, check)) {
            good = mid;
          } else {
            bad = mid;
            failedCheck = check;
          }
        }
      }
      r["kind"] = "margin";
      r["factor"] = f.name;
      r["direction"] = job.direction > 0 ? "up" : "down";
      r["nominal"] = f.nominal;
      r["searched_to"] = job.end;
      r["limit"] = good;
      r["first_failing"] = bracketed ? json(bad) : json(nullptr);
      r["bracketed"] = bracketed;
      r["failed_check"] = bracketed ? json(failedCheck) : json(nullptr);
      break;
    }
    case Job::Kind::LongHorizon: {
      const int cycles = s.spec.longHorizonCycles;
      const mj::SolutionReplay keep = replayOnce(s, w.input, nullptr, cycles);
      const Outcome o = judge(s, w, keep.report["replay"], keep.result.metrics.fellAt, false);
      // the base's distance from the plan (floating base: q[0..2] are base x, y, z)
      const bool base = s.context.model->floatingBase;
      double finalDrift = 0, maxDrift = 0;
      if (base)
        for (const auto& smp : keep.result.samples) {
          const double dpos = (smp.qPlan.head<3>() - smp.q.head<3>()).norm();
          maxDrift = std::max(maxDrift, dpos);
          finalDrift = dpos;
        }
      const double held = keep.result.metrics.cycles;
      r["kind"] = "long_horizon";
      r["cycles_requested"] = cycles;
      r["cycles"] = held;
      r["fell"] = keep.result.metrics.fell;
      r["fell_at_s"] = keep.result.metrics.fell ? json(keep.result.metrics.fellAt) : json(nullptr);
      r["passed"] = o.passed;
      r["failed_checks"] = o.failed;
      r["base_drift_final_m"] = base ? json(finalDrift) : json(nullptr);
      r["base_drift_max_m"] = base ? json(maxDrift) : json(nullptr);
      r["base_drift_per_cycle_m"] = base && held > 0 ? json(finalDrift / held) : json(nullptr);
      r["forward_speed_error_relative"] = o.replay.value("forward_speed_error_relative", json());
      r["base_orientation_rms_rad"] = o.replay.value("base_orientation_rms_rad", json());
      break;
    }
  }
  return r;
}

json sweepHeader(const Sweep& s, const std::string& solutionText, const SweepOptions& opt) {
  std::ostringstream key;
  key << solutionText << "\n--replay\n"
      << yamlText(s.scenario->replay) << "\n--validation\n"
      << yamlText(s.scenario->validation) << "\n--robustness\n"
      << yamlText(s.spec.source) << "\n"
      << s.spec.samples << " " << s.spec.seed << " " << s.spec.margins << " "
      << s.spec.longHorizonCycles << " " << s.jobs.size();
  json h;
  h["fingerprint"] = hex(fnv1a(key.str()));
  h["scenario"] = s.scenario->name;
  h["samples"] = s.spec.samples;
  h["seed"] = s.spec.seed;
  h["jobs"] = s.jobs.size();
  h["shard"] = opt.shardIndex;
  h["shards"] = opt.shardCount;
  json factors = json::array();
  for (const FactorSpec& f : s.spec.factors) {
    json d;
    d["name"] = f.name;
    d["distribution"] = f.distribution.kind == Distribution::Kind::Uniform ? "uniform" : "normal";
    d["parameters"] = {f.distribution.a, f.distribution.b};
    d["nominal"] = f.nominal;
    factors.push_back(d);
  }
  h["factors"] = factors;
  h["push_duration_s"] = s.spec.pushDuration;
  h["terrain_cell_m"] = s.spec.terrainCell;
  h["long_horizon_cycles"] = s.spec.longHorizonCycles;
  h["min_pass_rate"] = s.spec.minPassRate;
  h["replay_cycles"] = s.cycles;
  return h;
}

}  // namespace

RobustnessSpec robustnessSpec(const YAML::Node& section, const std::string& file) {
  RobustnessSpec spec;
  const YamlNode r(section, file, "robustness");
  if (!r.isMap()) r.fail("expected a map");
  r.expectKeys({"samples", "seed", "push_duration", "terrain_cell", "margins", "bisections",
                "long_horizon_cycles", "checks", "min_pass_rate", "factors"});
  spec.source = YAML::Clone(section);
  spec.samples = r.integer("samples", spec.samples);
  if (spec.samples < 1 || spec.samples > 1000000)
    r.at("samples").fail("expected a number of samples in 1..1000000");
  const int seed = r.integer("seed", 1);
  if (seed < 0) r.at("seed").fail("expected an integer >= 0");
  spec.seed = static_cast<unsigned>(seed);
  spec.pushDuration = r.number("push_duration", spec.pushDuration);
  if (!(spec.pushDuration > 0.0) || !std::isfinite(spec.pushDuration))
    r.at("push_duration").fail("expected a duration > 0 [s]");
  spec.terrainCell = r.number("terrain_cell", spec.terrainCell);
  if (!(spec.terrainCell >= 0.002) || !std::isfinite(spec.terrainCell))
    r.at("terrain_cell").fail("expected a cell size >= 0.002 [m]");
  spec.margins = r.boolean("margins", true);
  spec.bisections = r.integer("bisections", spec.bisections);
  if (spec.bisections < 1 || spec.bisections > 30)
    r.at("bisections").fail("expected 1..30 bisection steps");
  spec.longHorizonCycles = r.integer("long_horizon_cycles", 0);
  if (spec.longHorizonCycles < 0 || spec.longHorizonCycles > 100000)
    r.at("long_horizon_cycles").fail("expected 0..100000 cycles");
  spec.minPassRate = r.number("min_pass_rate", 0.0);
  if (!(spec.minPassRate >= 0.0 && spec.minPassRate <= 1.0))
    r.at("min_pass_rate").fail("expected a share of samples in [0, 1]");
  if (r.has("checks")) {
    for (const YamlNode& c : r.at("checks").elements()) spec.checks.push_back(c.asString());
    if (spec.checks.empty()) r.at("checks").fail("expected at least one check name");
  }
  if (!r.has("factors")) r.fail("missing key 'factors': expected at least one factor");
  const YamlNode fs = r.at("factors");
  if (!fs.isMap() || fs.keys().empty())
    fs.fail("expected a map of factors, e.g. mass: {uniform: [0.9, 1.1]}");
  for (const std::string& name : fs.keys()) {
    const auto it = std::find_if(factorTable().begin(), factorTable().end(),
                                 [&](const FactorInfo& f) { return name == f.name; });
    const YamlNode n = fs.at(name);
    if (it == factorTable().end())
      n.fail("unknown factor '" + name + "'; expected one of " + factorNames());
    n.expectKeys({"uniform", "normal"});
    FactorSpec f;
    f.name = name;
    f.kind = it->kind;
    f.nominal = it->nominal;
    f.domainLower = it->domainLower;
    f.domainUpper = it->domainUpper;
    if (n.has("uniform") == n.has("normal"))
      n.fail("expected one distribution: uniform: [lo, hi] or normal: [mean, std]");
    const bool uniform = n.has("uniform");
    const YamlNode d = n.at(uniform ? "uniform" : "normal");
    const std::vector<double> p = d.asNumbers();
    if (p.size() != 2 || !std::isfinite(p[0]) || !std::isfinite(p[1]))
      d.fail(uniform ? "expected [lo, hi]" : "expected [mean, std]");
    f.distribution.kind = uniform ? Distribution::Kind::Uniform : Distribution::Kind::Normal;
    f.distribution.a = p[0];
    f.distribution.b = p[1];
    if (uniform && p[1] < p[0])
      d.fail("expected lo <= hi, got [" + std::to_string(p[0]) + ", " + std::to_string(p[1]) + "]");
    if (!uniform && p[1] < 0) d.fail("expected a standard deviation >= 0");
    const double lo = f.distribution.lower(), hi = f.distribution.upper();
    const bool below = it->exclusiveLower ? lo <= it->domainLower : lo < it->domainLower;
    if (uniform && (below || hi > it->domainUpper))
      d.fail(std::string("the range of '") + name + "' must lie in " +
             (it->exclusiveLower ? "(" : "[") + std::to_string(it->domainLower) + ", " +
             (std::isfinite(it->domainUpper) ? std::to_string(it->domainUpper) : "inf") +
             "] (a negative or zero value has no meaning here)");
    if (!uniform && (it->exclusiveLower ? p[0] <= it->domainLower : p[0] < it->domainLower))
      d.fail(std::string("the mean of '") + name + "' must be above " +
             std::to_string(it->domainLower));
    if (it->exclusiveLower) f.domainLower = 1e-3 * std::max(std::abs(hi), 1e-3);
    spec.factors.push_back(f);
  }
  return spec;
}

json robustnessSweep(const RunScenario& scenario, const std::string& solutionPath,
                     const RobustnessSpec& specIn, const SweepOptions& opt) {
  Sweep s;
  s.scenario = &scenario;
  s.spec = specIn;
  if (opt.samples >= 0) {
    if (opt.samples < 1) throw std::invalid_argument("--samples: expected a number >= 1");
    s.spec.samples = opt.samples;
  }
  if (opt.seed >= 0) s.spec.seed = static_cast<unsigned>(opt.seed);
  if (opt.noMargins) s.spec.margins = false;
  if (opt.longHorizonCycles >= 0) s.spec.longHorizonCycles = opt.longHorizonCycles;
  if (opt.shardCount < 1 || opt.shardIndex < 1 || opt.shardIndex > opt.shardCount)
    throw std::invalid_argument("--shard " + std::to_string(opt.shardIndex) + "/" +
                                std::to_string(opt.shardCount) + ": expected I/N with 1 <= I <= N");
  if (opt.threads < 0) throw std::invalid_argument("--threads: expected a number >= 0");

  // the solution and the replay settings, checked before any replay
  const mj::SolutionDocument doc = mj::loadSolutionFile(solutionPath);
  s.input = mj::inputFromSolution(doc);
  s.input.name = scenario.name;
  s.input.replay = scenario.replay;
  s.input.configFile = scenario.file;
  const mj::ReplaySetup setup = mj::replaySetup(s.input, {});
  const Model& model = *s.input.model;
  s.cycles = setup.cycles;
  SweepContext& c = s.context;
  c.model = &model;
  c.timestep = setup.mjcf.timestep;
  for (int i = 0; i < model.nv; ++i) {
    const bool base = model.floatingBase && i < 6;
    if (model.jointType[i] == JointType::Prismatic)
      c.positionCoords.push_back(i);
    else if (base)
      c.baseAngleCoords.push_back(i);
    else
      c.angleCoords.push_back(i);
  }
  {
    // the compiled plant: which bodies carry mass, and the base body pushes act on
    const std::string xml = mj::exportMjcf(model, setup.mjcf);
    const mj::ModelPtr m = mj::loadXmlString(xml, "model.xml");
    c.nbody = m->nbody;
    for (int b = 1; b < m->nbody; ++b)
      if (m->body_mass[b] > 0) c.massBodies.push_back(b);
    if (model.floatingBase) {
      const int j = mj_name2id(m.get(), mjOBJ_JOINT, model.jointName[5].c_str());
      if (j >= 0) {
        c.baseBodyId = m->jnt_bodyid[j];
        const char* name = mj_id2name(m.get(), mjOBJ_BODY, c.baseBodyId);
        c.baseBody = name ? name : "";
      }
    }
  }
  const YamlNode spec(s.spec.source, scenario.file, "robustness");
  for (FactorSpec& f : s.spec.factors) {
    const YamlNode n = spec.at("factors").at(f.name);
    if ((f.kind == FactorKind::Push || f.kind == FactorKind::Payload ||
         f.kind == FactorKind::InitialBaseAngle) &&
        c.baseBody.empty())
      n.fail("'" + f.name + "' needs a floating base to act on");
    if (f.kind == FactorKind::Friction) f.nominal = setup.mjcf.friction[0];
    if (f.kind == FactorKind::Latency) f.nominal = setup.replay.latency;
    if (f.kind == FactorKind::CommandLatency) f.nominal = setup.replay.commandLatency;
    if (f.kind == FactorKind::PositionNoise) f.nominal = setup.replay.positionNoise;
    if (f.kind == FactorKind::VelocityNoise) f.nominal = setup.replay.velocityNoise;
  }
  // the checks named in `checks` exist in the validation that judges the samples (on a clone:
  // building a map from another's nodes writes to the other's memory, which callers may share)
  const YAML::Node validation = YAML::Clone(scenario.validation);
  {
    json probe = json::object();
    for (const char* k : {"base_orientation_rms_rad", "contact_agreement", "support_force_ratio",
                          "friction_ratio", "reserve_to_muscle_ratio", "cycles_requested"})
      probe[k] = 0.0;
    probe["periodic"] = true;
    const YAML::Node full =
        validation && !validation.IsNull() ? validation : recommendedValidation(probe);
    for (size_t i = 0; i < s.spec.checks.size(); ++i)
      if (!full[s.spec.checks[i]])
        spec.at("checks").elements()[i].fail("'" + s.spec.checks[i] +
                                             "' is not a check of the scenario's validation");
    if (judgedValidation(validation, s.spec, probe).size() == 0)
      spec.fail("no validation check is left to judge the samples");
  }
  // a terrain factor: the floor is a height field over the whole path, with room for the noise
  for (const FactorSpec& f : s.spec.factors) {
    if (f.kind != FactorKind::Terrain) continue;
    const double travel = setup.period > 0 && model.floatingBase
                              ? std::max(std::abs(setup.shift[0]), std::abs(setup.shift[1])) *
                                    std::max(setup.cycles, s.spec.longHorizonCycles)
                              : 0.0;
    c.terrainHalfSize = travel + 1.0;
    c.terrainCells = std::min(
        1001, static_cast<int>(std::ceil(2.0 * c.terrainHalfSize / s.spec.terrainCell)) + 1);
    // ±4 standard deviations of the largest sampled noise, or of four times it (margins)
    c.terrainMaxHeight =
        std::max(0.01, 8.0 * std::max(f.distribution.upper(), 0.0) * (s.spec.margins ? 4.0 : 1.0));
  }
  if (s.spec.longHorizonCycles > 0 && !(setup.period > 0))
    spec.at("long_horizon_cycles").fail("the plan is not periodic (replay.periodic)");

  // the jobs
  s.jobs.push_back({Job::Kind::Nominal});
  for (int i = 0; i < s.spec.samples; ++i) s.jobs.push_back({Job::Kind::Sample, i});
  if (s.spec.margins) {
    for (size_t k = 0; k < s.spec.factors.size(); ++k) {
      const FactorSpec& f = s.spec.factors[k];
      for (int dir : {-1, 1}) {
        const double bound = dir > 0 ? f.distribution.upper() : f.distribution.lower();
        const double reach = dir * (bound - f.nominal);
        if (!(reach > 1e-12)) continue;
        const double end = std::clamp(f.nominal + dir * 4.0 * reach, f.domainLower, f.domainUpper);
        s.jobs.push_back({Job::Kind::Margin, 0, static_cast<int>(k), dir, end});
      }
    }
  }
  if (s.spec.longHorizonCycles > 0) s.jobs.push_back({Job::Kind::LongHorizon});

  // the solution as stored (paths unresolved): the same file gives the same fingerprint
  const std::string solutionText = doc.doc.dump();
  json out;
  out["kind"] = "colloco.robustness.partial";
  out["sweep"] = sweepHeader(s, solutionText, opt);

  // this shard's jobs; long ones (margins) first so that threads finish together
  std::vector<int> mine;
  for (int j = 0; j < static_cast<int>(s.jobs.size()); ++j)
    if (j % opt.shardCount == opt.shardIndex - 1) mine.push_back(j);
  std::stable_sort(mine.begin(), mine.end(), [&](int a, int b) {
    const auto weight = [&](int j) {
      const Job::Kind k = s.jobs[static_cast<size_t>(j)].kind;
      return k == Job::Kind::LongHorizon ? 0 : k == Job::Kind::Margin ? 1 : 2;
    };
    return weight(a) < weight(b);
  });
  std::vector<json> results(s.jobs.size());
  const int threads = std::max(
      1, std::min<int>(
             opt.threads > 0 ? opt.threads : static_cast<int>(std::thread::hardware_concurrency()),
             static_cast<int>(mine.size())));
  std::atomic<size_t> next{0};
  std::mutex mutex;
  int done = 0, failed = 0;
  std::exception_ptr error;
  const auto worker = [&](const Worker& w) {
    for (;;) {
      const size_t n = next.fetch_add(1);
      if (n >= mine.size()) return;
      const int j = mine[n];
      json r;
      try {
        r = runJob(s, w, j);
      } catch (const InputFileError&) {
        const std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
        next = mine.size();
        return;
      } catch (const std::exception& e) {
        // a replay that breaks down numerically counts as a failed sample, with the reason
        r = {{"job", j}, {"error", e.what()}, {"passed", false}};
        const Job& job = s.jobs[static_cast<size_t>(j)];
        r["kind"] = job.kind == Job::Kind::Sample    ? "sample"
                    : job.kind == Job::Kind::Margin  ? "margin"
                    : job.kind == Job::Kind::Nominal ? "nominal"
                                                     : "long_horizon";
        if (job.kind == Job::Kind::Sample) {
          r["index"] = job.index;
          r["factors"] = factorsJson(s.spec, sampleValues(s.spec, s.context, j));
          r["failed_checks"] = json::array({"error"});
          r["first_failure"] = {{"check", "error"}, {"time_s", nullptr}};
          r["metrics"] = json::object();
        } else {
          const std::lock_guard<std::mutex> lock(mutex);
          if (!error) error = std::current_exception();
          next = mine.size();
          return;
        }
      }
      const std::lock_guard<std::mutex> lock(mutex);
      if (r["kind"] == "sample" && !r["passed"].get<bool>()) ++failed;
      results[static_cast<size_t>(j)] = std::move(r);
      ++done;
      if (opt.progress) opt.progress(done, static_cast<int>(mine.size()), failed);
    }
  };
  {
    // each thread gets its own copies of the replay and validation maps
    std::vector<Worker> workers;
    for (int t = 0; t < threads; ++t) {
      Worker w{s.input, YAML::Clone(validation)};
      // reset, not assignment: assigning to a yaml-cpp node rewrites the node it shares
      w.input.replay.reset(YAML::Clone(s.input.replay));
      workers.push_back(std::move(w));
    }
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t)
      pool.emplace_back(worker, std::cref(workers[static_cast<size_t>(t)]));
    worker(workers[0]);
    for (auto& th : pool) th.join();
  }
  if (error) std::rethrow_exception(error);
  json jobs = json::array();
  for (int j : mine) jobs.push_back(results[static_cast<size_t>(j)]);
  std::sort(jobs.begin(), jobs.end(),
            [](const json& a, const json& b) { return a["job"].get<int>() < b["job"].get<int>(); });
  out["jobs"] = jobs;
  // the document as it would be read back: merged and single runs summarize the same numbers
  return json::parse(out.dump());
}

json mergeRobustnessParts(const std::vector<json>& parts, const std::vector<std::string>& names) {
  if (parts.empty()) throw std::invalid_argument("robustness merge: no partial files given");
  const auto name = [&](size_t i) { return i < names.size() ? names[i] : "#" + std::to_string(i); };
  const auto header = [&](size_t i) -> const json& {
    const json& p = parts[i];
    if (!p.is_object() || p.value("kind", "") != "colloco.robustness.partial" ||
        !p.contains("sweep") || !p.contains("jobs") || !p["jobs"].is_array() ||
        !p["sweep"].contains("fingerprint") || !p["sweep"].contains("shards") ||
        !p["sweep"].contains("shard") || !p["sweep"].contains("jobs"))
      throw std::invalid_argument(name(i) +
                                  ": not a partial robustness file (colloco robustness --shard)");
    return p["sweep"];
  };
  const json& h0 = header(0);
  const int shards = h0["shards"].get<int>();
  std::vector<int> seen(static_cast<size_t>(std::max(shards, 1)), -1);
  const size_t total = h0["jobs"].get<size_t>();
  std::vector<json> jobs(total);
  for (size_t i = 0; i < parts.size(); ++i) {
    const json& h = header(i);
    if (h["fingerprint"] != h0["fingerprint"] || h["shards"] != h0["shards"] ||
        h["jobs"] != h0["jobs"])
      throw std::invalid_argument(name(i) + " belongs to another sweep than " + name(0) +
                                  " (fingerprint " + h["fingerprint"].get<std::string>() +
                                  " against " + h0["fingerprint"].get<std::string>() + ")");
    const int shard = h["shard"].get<int>();
    if (shard < 1 || shard > shards)
      throw std::invalid_argument(name(i) + ": shard " + std::to_string(shard) + " of " +
                                  std::to_string(shards));
    if (seen[static_cast<size_t>(shard - 1)] >= 0)
      throw std::invalid_argument(name(i) + " repeats shard " + std::to_string(shard) + "/" +
                                  std::to_string(shards) + " of " +
                                  name(static_cast<size_t>(seen[static_cast<size_t>(shard - 1)])));
    seen[static_cast<size_t>(shard - 1)] = static_cast<int>(i);
    for (const json& j : parts[i]["jobs"]) {
      const size_t k = j.at("job").get<size_t>();
      if (k >= total || static_cast<int>(k % shards) != shard - 1)
        throw std::invalid_argument(name(i) + ": job " + std::to_string(k) +
                                    " does not belong to shard " + std::to_string(shard));
      jobs[k] = j;
    }
  }
  std::string missing;
  for (int k = 0; k < shards; ++k)
    if (seen[static_cast<size_t>(k)] < 0)
      missing += (missing.empty() ? "" : ", ") + std::to_string(k + 1);
  if (!missing.empty())
    throw std::invalid_argument("robustness merge: shards " + missing + " of " +
                                std::to_string(shards) + " are missing");
  for (size_t k = 0; k < total; ++k)
    if (jobs[k].is_null())
      throw std::invalid_argument("robustness merge: job " + std::to_string(k) + " is missing");
  json out;
  out["kind"] = "colloco.robustness.partial";
  out["sweep"] = h0;
  out["sweep"]["shard"] = 1;
  out["sweep"]["shards"] = 1;
  out["jobs"] = jobs;
  return out;
}

namespace {

double quantile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double pos = p * (v.size() - 1);
  const size_t i = static_cast<size_t>(std::floor(pos));
  const double f = pos - i;
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

json numberOrNull(double x) {
  return std::isfinite(x) ? json(x) : json(nullptr);
}

}  // namespace

json summarizeRobustness(const json& complete) {
  if (!complete.is_object() || !complete.contains("sweep") || !complete.contains("jobs"))
    throw std::invalid_argument("robustness: not a sweep result");
  const json& sweep = complete["sweep"];
  if (sweep.value("shards", 1) != 1)
    throw std::invalid_argument("robustness: a partial result (merge the shards first)");
  const json& jobs = complete["jobs"];
  if (jobs.size() != sweep["jobs"].get<size_t>())
    throw std::invalid_argument("robustness: the result lacks jobs");
  json out;
  out["scenario"] = sweep["scenario"];
  out["fingerprint"] = sweep["fingerprint"];
  out["seed"] = sweep["seed"];
  out["factors"] = sweep["factors"];
  out["push_duration_s"] = sweep["push_duration_s"];
  out["replay_cycles"] = sweep["replay_cycles"];

  std::vector<const json*> samples;
  json margins = json::array();
  json longHorizon = nullptr, nominal = nullptr;
  for (const json& j : jobs) {
    const std::string kind = j.value("kind", "");
    if (kind == "sample") samples.push_back(&j);
    if (kind == "margin") margins.push_back(j);
    if (kind == "long_horizon") longHorizon = j;
    if (kind == "nominal") nominal = j;
  }
  const int n = static_cast<int>(samples.size());
  int passed = 0;
  for (const json* s : samples) passed += (*s)["passed"].get<bool>();
  const double p = n > 0 ? double(passed) / n : 0.0;
  // Wilson score interval, 95 % (z = 1.959964)
  const double z = 1.959964, z2 = z * z;
  const double centre = (p + z2 / (2.0 * n)) / (1.0 + z2 / n);
  const double half = z * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n)) / (1.0 + z2 / n);
  out["samples"] = n;
  out["samples_passed"] = passed;
  out["samples_failed"] = n - passed;
  out["pass_rate"] = p;
  out["wilson_95"] = {std::max(0.0, centre - half), std::min(1.0, centre + half)};
  if (!nominal.is_null()) {
    nominal.erase("job");
    nominal.erase("kind");
  }
  out["nominal"] = nominal;

  // metric distributions over the samples (the judged checks' values)
  std::vector<std::string> metricNames;
  for (const json* s : samples)
    for (auto it = (*s)["metrics"].begin(); it != (*s)["metrics"].end(); ++it)
      if (std::find(metricNames.begin(), metricNames.end(), it.key()) == metricNames.end())
        metricNames.push_back(it.key());
  json metrics = json::object();
  for (const std::string& m : metricNames) {
    std::vector<double> v;
    int trues = 0, bools = 0;
    for (const json* s : samples) {
      const json& x = (*s)["metrics"].value(m, json());
      if (x.is_boolean()) ++bools, trues += x.get<bool>();
      if (x.is_number()) v.push_back(x.get<double>());
    }
    json d;
    if (bools > 0) {
      d["true_fraction"] = double(trues) / bools;
    } else {
      d["median"] = numberOrNull(quantile(v, 0.5));
      d["p05"] = numberOrNull(quantile(v, 0.05));
      d["p95"] = numberOrNull(quantile(v, 0.95));
      d["min"] = v.empty() ? json(nullptr) : json(*std::min_element(v.begin(), v.end()));
      d["max"] = v.empty() ? json(nullptr) : json(*std::max_element(v.begin(), v.end()));
      d["count"] = v.size();
    }
    metrics[m] = d;
  }
  // the worst value: on the side of the check's bound (the nominal replay's checks)
  if (nominal.is_object())
    for (const json& c : nominal.value("checks", json::array())) {
      const std::string m = c["name"].get<std::string>();
      if (!metrics.contains(m) || !metrics[m].contains("max")) continue;
      const json& lim = c["limit"];
      if (lim.contains("max_abs"))
        metrics[m]["worst"] =
            std::abs(metrics[m]["max"].get<double>()) > std::abs(metrics[m]["min"].get<double>())
                ? metrics[m]["max"]
                : metrics[m]["min"];
      else if (lim.contains("min") && !lim.contains("max"))
        metrics[m]["worst"] = metrics[m]["min"];
      else
        metrics[m]["worst"] = metrics[m]["max"];
    }
  out["metrics"] = metrics;

  json failures = json::array();
  std::map<std::string, int> firstCounts;
  for (const json* s : samples) {
    if ((*s)["passed"].get<bool>()) continue;
    json f;
    f["index"] = (*s)["index"];
    f["factors"] = (*s)["factors"];
    f["failed_checks"] = (*s)["failed_checks"];
    f["first_failure"] = (*s)["first_failure"];
    if (s->contains("error")) f["error"] = (*s)["error"];
    ++firstCounts[(*s)["first_failure"].value("check", "")];
    failures.push_back(f);
  }
  out["failures"] = failures;
  json table = json::array();
  for (const json* s : samples)
    table.push_back({{"index", (*s)["index"]},
                     {"passed", (*s)["passed"]},
                     {"factors", (*s)["factors"]},
                     {"metrics", (*s)["metrics"]}});
  out["sample_results"] = table;
  json firstOf = json::object();
  for (const auto& kv : firstCounts) firstOf[kv.first] = kv.second;
  out["first_failed_check_counts"] = firstOf;

  // sensitivity: point-biserial correlation between the factor's value and failure
  json sensitivity = json::array();
  for (const json& f : sweep["factors"]) {
    const std::string name = f["name"].get<std::string>();
    std::vector<std::pair<double, int>> xs;
    for (const json* s : samples)
      xs.push_back({(*s)["factors"][name].get<double>(), (*s)["passed"].get<bool>() ? 0 : 1});
    double mx = 0, my = 0;
    for (const auto& [x, y] : xs) mx += x, my += y;
    mx /= std::max<size_t>(xs.size(), 1);
    my /= std::max<size_t>(xs.size(), 1);
    double sxy = 0, sxx = 0, syy = 0;
    for (const auto& [x, y] : xs) {
      sxy += (x - mx) * (y - my);
      sxx += (x - mx) * (x - mx);
      syy += (y - my) * (y - my);
    }
    const double r = sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;
    std::sort(xs.begin(), xs.end());
    const size_t h = xs.size() / 2;
    int lowPass = 0, highPass = 0;
    for (size_t i = 0; i < xs.size(); ++i) (i < h ? lowPass : highPass) += 1 - xs[i].second;
    json e;
    e["factor"] = name;
    e["correlation_with_failure"] = r;
    e["pass_rate_lower_half"] = h > 0 ? json(double(lowPass) / h) : json(nullptr);
    e["pass_rate_upper_half"] =
        xs.size() > h ? json(double(highPass) / (xs.size() - h)) : json(nullptr);
    sensitivity.push_back(e);
  }
  std::stable_sort(sensitivity.begin(), sensitivity.end(), [](const json& a, const json& b) {
    return std::abs(a["correlation_with_failure"].get<double>()) >
           std::abs(b["correlation_with_failure"].get<double>());
  });
  out["sensitivity"] = sensitivity;

  // margins, relative to the sampled range in their direction
  json marginOut = json::array();
  std::string breaksFirst;
  double smallest = HUGE_VAL;
  for (json m : margins) {
    const std::string name = m["factor"].get<std::string>();
    m.erase("job");
    m.erase("kind");
    if (m.contains("error")) {
      marginOut.push_back(m);
      continue;
    }
    double bound = 0;
    for (const json& f : sweep["factors"])
      if (f["name"] == name) {
        const double a = f["parameters"][0].get<double>(), b = f["parameters"][1].get<double>();
        const bool uniform = f["distribution"] == "uniform";
        bound = m["direction"] == "up" ? (uniform ? b : a + 3 * b) : (uniform ? a : a - 3 * b);
      }
    const double nominalValue = m["nominal"].get<double>();
    const double range = std::abs(bound - nominalValue);
    const double rel = range > 0 ? std::abs(m["limit"].get<double>() - nominalValue) / range : 0;
    m["sampled_bound"] = bound;
    m["relative_to_sampled_range"] = rel;
    if (m["bracketed"].get<bool>() && rel < smallest) {
      smallest = rel;
      breaksFirst = name + " (" + m["direction"].get<std::string>() + ")";
    }
    marginOut.push_back(m);
  }
  out["margins"] = marginOut;
  out["breaks_first"] = breaksFirst.empty() ? json(nullptr) : json(breaksFirst);
  if (!longHorizon.is_null()) {
    longHorizon.erase("job");
    longHorizon.erase("kind");
  }
  out["long_horizon"] = longHorizon;
  return out;
}

namespace {

// What a sample's value of the factor is, with its unit (the scalar of FactorValues).
std::string factorAxisLabel(const std::string& name) {
  static const std::map<std::string, std::string> labels = {
      {"mass", "mass scale, mean over the links"},
      {"inertia", "inertia scale, mean over the links"},
      {"com_offset", "centre-of-mass offset, mean over the links [m]"},
      {"payload", "payload [kg]"},
      {"friction", "friction coefficient"},
      {"contact_stiffness", "contact stiffness scale"},
      {"contact_damping", "contact damping scale"},
      {"kp", "kp scale"},
      {"kd", "kd scale"},
      {"latency", "servo-loop latency [s]"},
      {"command_latency", "command latency [s]"},
      {"position_noise", "position noise std [rad or m]"},
      {"velocity_noise", "velocity noise std [rad/s or m/s]"},
      {"initial_position", "initial base position error, RMS [m]"},
      {"initial_angle", "initial joint angle error, RMS [rad]"},
      {"initial_base_angle", "initial base angle error, RMS [rad]"},
      {"initial_velocity", "initial velocity error, RMS"},
      {"push", "push [N]"},
      {"terrain", "terrain height std [m]"}};
  const auto it = labels.find(name);
  return it != labels.end() ? it->second : name;
}

// A metric of the replay report with its unit, from the name's suffix (joint_rms_rad → [rad]).
std::string metricAxisLabel(const std::string& name) {
  static const std::vector<std::pair<std::string, std::string>> units = {{"_rad", "rad"},
                                                                         {"_m", "m"},
                                                                         {"_s", "s"},
                                                                         {"_bw", "body weights"},
                                                                         {"_relative", "fraction"},
                                                                         {"_fraction", "fraction"},
                                                                         {"_ratio", "ratio"},
                                                                         {"_kg", "kg"}};
  for (const auto& [suffix, unit] : units)
    if (name.size() > suffix.size() &&
        name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
      return name + " [" + unit + "]";
  if (name == "cycles") return "cycles [count]";
  if (name == "contact_agreement") return "contact_agreement [fraction]";
  return name;
}

}  // namespace

std::vector<std::string> writeRobustnessFigures(const std::string& dir, const json& summary) {
  using report::Figure;
  using report::Panel;
  using report::Series;
  std::vector<std::string> written;
  createDirectories(dir);
  const json& samples = summary.at("sample_results");
  const auto save = [&](const std::string& stem, const Figure& f, int rows) {
    report::FigureOptions o;
    o.heightPerRow = rows > 2 ? 300 : 380;
    report::plotFigure((std::filesystem::path(dir) / stem).string(), f, o);
    written.push_back(stem);
  };
  // pass rate against each factor: five bins of equal count
  Figure rate;
  rate.title = "Pass rate against each factor (" + std::to_string(samples.size()) + " samples)";
  rate.columns = 2;
  for (const json& f : summary.at("factors")) {
    const std::string name = f["name"].get<std::string>();
    std::vector<std::pair<double, double>> xs;
    for (const json& s : samples)
      xs.push_back({s["factors"][name].get<double>(), s["passed"].get<bool>() ? 1.0 : 0.0});
    std::sort(xs.begin(), xs.end());
    const size_t bins = std::min<size_t>(5, xs.size());
    Series line;
    line.label = "pass rate per fifth of the samples";
    line.style = Series::Style::LinesPoints;
    for (size_t b = 0; b < bins; ++b) {
      const size_t i0 = b * xs.size() / bins, i1 = (b + 1) * xs.size() / bins;
      double x = 0, y = 0;
      for (size_t i = i0; i < i1; ++i) x += xs[i].first, y += xs[i].second;
      line.x.push_back(x / (i1 - i0));
      line.y.push_back(y / (i1 - i0));
    }
    Panel p;
    p.title = name;
    p.xLabel = factorAxisLabel(name);
    p.yLabel = "pass rate [fraction]";
    p.yMin = 0.0;
    p.yMax = 1.05;
    p.legend = "off";
    if (!line.x.empty()) p.series.push_back(line);
    if (!p.series.empty()) rate.panels.push_back(p);
  }
  if (!rate.panels.empty()) save("robustness_pass_rate", rate, (int(rate.panels.size()) + 1) / 2);

  // distributions of the judged metrics, with the check's limit
  std::map<std::string, double> limits;
  if (summary.contains("nominal") && summary["nominal"].is_object())
    for (const json& c : summary["nominal"].value("checks", json::array()))
      for (const char* k : {"max", "min", "max_abs"})
        if (c["limit"].contains(k)) limits[c["name"].get<std::string>()] = c["limit"][k];
  Figure hist;
  hist.title = "Metrics over the samples (dashed: the check's limit)";
  hist.columns = 2;
  for (auto it = summary.at("metrics").begin(); it != summary.at("metrics").end(); ++it) {
    if (!it.value().contains("median")) continue;
    std::vector<double> v;
    for (const json& s : samples) {
      const json& x = s["metrics"].value(it.key(), json());
      if (x.is_number() && std::isfinite(x.get<double>())) v.push_back(x.get<double>());
    }
    if (v.empty()) continue;
    double lo = *std::min_element(v.begin(), v.end()), hi = *std::max_element(v.begin(), v.end());
    const auto lim = limits.find(it.key());
    if (lim != limits.end()) lo = std::min(lo, lim->second), hi = std::max(hi, lim->second);
    if (!(hi > lo)) hi = lo + 1e-9 + 1e-6 * std::abs(lo);
    const int bins = 20;
    std::vector<double> count(bins, 0.0);
    for (double x : v)
      count[static_cast<size_t>(std::clamp(int((x - lo) / (hi - lo) * bins), 0, bins - 1))] += 1;
    Series h;
    h.label = "samples";
    h.style = Series::Style::Steps;
    for (int b = 0; b <= bins; ++b) {
      h.x.push_back(lo + (hi - lo) * b / bins);
      h.y.push_back(count[static_cast<size_t>(std::min(b, bins - 1))]);
    }
    Panel p;
    p.title = it.key();
    p.xLabel = metricAxisLabel(it.key());
    p.yLabel = "samples [count]";
    p.legend = "off";
    p.yMin = 0.0;
    // room on both sides, so that a limit at the end of the range is not hidden by the border
    p.xMin = lo - 0.05 * (hi - lo);
    p.xMax = hi + 0.05 * (hi - lo);
    p.series.push_back(h);
    if (lim != limits.end()) {
      const double top = *std::max_element(count.begin(), count.end());
      Series l("limit", {lim->second, lim->second}, {0.0, top});
      l.dashed = true;
      l.color = "#d62728";
      p.series.push_back(l);
    }
    hist.panels.push_back(p);
  }
  if (!hist.panels.empty()) save("robustness_metrics", hist, (int(hist.panels.size()) + 1) / 2);

  // margins, as multiples of the sampled range on each side of the nominal value
  Panel mp;
  mp.title = "One-at-a-time margins (|limit − nominal| / |sampled bound − nominal|)";
  mp.xLabel = "margin / sampled range [ratio] (down < 0 < up); ±1: the sampled bounds";
  mp.yLabel = "factor";
  mp.legend = "outside right top";
  int row = 0;
  double reach = 1.0;
  for (const json& f : summary.at("factors")) {
    const std::string name = f["name"].get<std::string>();
    double down = 0, up = 0;
    bool any = false;
    for (const json& m : summary.at("margins")) {
      if (m["factor"] != name || !m.contains("relative_to_sampled_range")) continue;
      any = true;
      const double rel = m["relative_to_sampled_range"].get<double>();
      (m["direction"] == "up" ? up : down) = m["direction"] == "up" ? rel : -rel;
    }
    ++row;
    mp.yTics.push_back({double(row), name});
    if (!any) continue;
    reach = std::max({reach, up, -down});
    Series s(name, {down, 0.0, up}, {double(row), double(row), double(row)});
    s.style = Series::Style::LinesPoints;
    s.width = 4.0;
    mp.series.push_back(s);
  }
  if (!mp.series.empty()) {
    for (double x : {-1.0, 1.0}) {
      Series b("", {x, x}, {0.5, row + 0.5});
      b.dashed = true;
      b.color = "#7f7f7f";
      b.width = 1.0;
      mp.series.push_back(b);
    }
    mp.xMin = -1.1 * reach;
    mp.xMax = 1.1 * reach;
    mp.yMin = 0.5;
    mp.yMax = row + 0.5;
    Figure mf;
    mf.title = "Margins: how far each factor moves, alone, before the plan fails";
    mf.panels.push_back(mp);
    save("robustness_margins", mf, 1);
  }
  return written;
}

}  // namespace colloco::run
