#include "run_figures.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/scenario/scenario.hpp"
#include "colloco/util/file_io.hpp"

namespace colloco::cli {

namespace {

namespace fs = std::filesystem;
using report::Figure;
using report::Panel;
using report::Series;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDeg = 180.0 / 3.14159265358979323846;
// ctrlrange bounds at or beyond this are MuJoCo's stand-in for an open side (mjcf.cpp)
constexpr double kOpenCtrl = 1e9;
// the most replay samples a figure draws
constexpr size_t kPlotSamples = 2000;

std::vector<int> actuatedJoints(const Model& model) {
  std::vector<int> index;
  for (int i = 0; i < model.nv; ++i)
    if (model.actuated[i]) index.push_back(i);
  return index;
}

bool prismatic(const Model& model, int i) {
  return static_cast<size_t>(i) < model.jointType.size() &&
         model.jointType[i] == JointType::Prismatic;
}

// the unit of joint i's position, velocity or force
std::string positionUnit(const Model& model, int i) {
  return prismatic(model, i) ? "m" : "rad";
}
std::string velocityUnit(const Model& model, int i) {
  return prismatic(model, i) ? "m/s" : "rad/s";
}
std::string forceUnit(const Model& model, int i) {
  return prismatic(model, i) ? "N" : "N·m";
}

// "rad", "m" or "rad or m" over the actuated joints
std::string commonPositionUnit(const Model& model, const std::vector<int>& joints) {
  bool rad = false, m = false;
  for (int i : joints) (prismatic(model, i) ? m : rad) = true;
  return rad && m ? "rad or m" : m ? "m" : "rad";
}

std::vector<double> sampleTimes(const mj::ReplayResult& r) {
  std::vector<double> t;
  t.reserve(r.samples.size());
  for (const auto& s : r.samples) t.push_back(s.t);
  return t;
}

// the plan's time within its cycle for a replay time (periodic plans), else t
double cycleTime(const RunFigureData& d, double t) {
  const double t0 = d.plan->startTime();
  return d.period > 0 ? t0 + std::fmod(std::max(0.0, t - t0), d.period) : t;
}

int phaseIndex(const Trajectory& plan, double t) {
  return std::clamp(plan.phaseAt(t), 0, static_cast<int>(plan.phases.size()) - 1);
}

// The plan's force on `foot` at replay time t: zero where the plan has no force for it.
Vec3 plannedForce(const RunFigureData& d, const std::string& foot, double t) {
  return mj::plannedContactForce(*d.plan, d.planForces, foot, cycleTime(d, t));
}

Panel panel(const std::string& title, const std::string& yLabel) {
  Panel p;
  p.title = title;
  p.xLabel = "t [s]";
  p.yLabel = yLabel;
  return p;
}

// rows of panels: the figure's columns for `n` panels
int columnsFor(size_t n) {
  return n <= 1 ? 1 : n <= 4 ? 2 : 3;
}

// A grid of panels has each panel's legend below its axes (a legend at the right of every
// panel would take a third of the width); a single panel keeps it at the right.
Figure legendsBelow(Figure f) {
  if (f.panels.size() > 1)
    for (Panel& p : f.panels)
      if (p.legend != "off") p.legend = "below";
  return f;
}

// per actuated joint: the plan's and MuJoCo's value of a per-joint quantity
std::optional<Figure> perJointComparison(const RunFigureData& d, const std::string& title,
                                         const VecX mj::ReplaySample::*plan,
                                         const VecX mj::ReplaySample::*sim, bool velocity) {
  checkRunFigureData(d);
  const Model& model = *d.model;
  const std::vector<int> joints = actuatedJoints(model);
  if (d.replay->samples.empty() || joints.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  Figure f;
  f.title = title;
  f.columns = columnsFor(joints.size());
  for (int i : joints) {
    std::vector<double> yp, ys;
    for (const auto& s : d.replay->samples) {
      yp.push_back((s.*plan)[i]);
      ys.push_back((s.*sim)[i]);
    }
    const std::string unit = velocity ? velocityUnit(model, i) : positionUnit(model, i);
    Panel p = panel(model.jointName[i], (velocity ? "v [" : "q [") + unit + "]");
    // the plan drawn last: its thin dashed line stays visible on MuJoCo's
    p.series.push_back(report::simulationSeries("MuJoCo", t, ys));
    p.series.push_back(report::planSeries("plan", t, yp));
    f.panels.push_back(std::move(p));
  }
  return legendsBelow(std::move(f));
}

void checkPlanMaps(const std::vector<std::map<std::string, std::vector<Vec3>>>& maps,
                   const Trajectory& plan, const char* what) {
  if (maps.empty()) return;
  if (maps.size() != plan.phases.size())
    throw std::invalid_argument(std::string("run figures: ") + what + ": " +
                                std::to_string(maps.size()) + " phases, the plan has " +
                                std::to_string(plan.phases.size()));
  for (size_t p = 0; p < maps.size(); ++p)
    for (const auto& [contact, values] : maps[p])
      if (values.size() != static_cast<size_t>(plan.phases[p].gridPoints()))
        throw std::invalid_argument(std::string("run figures: ") + what + " of '" + contact +
                                    "' in phase " + std::to_string(p) + ": " +
                                    std::to_string(values.size()) + " values for " +
                                    std::to_string(plan.phases[p].gridPoints()) + " grid points");
}

// the normal force above which a foot bears load: 5 % of the weight shared by the feet [N]
double loadedForce(const RunFigureData& d) {
  const double weight = d.model->totalMass() * d.model->gravity.norm();
  return 0.05 * weight / static_cast<double>(std::max<size_t>(1, d.feet.size()));
}

}  // namespace

void checkRunFigureData(const RunFigureData& d) {
  if (!d.model || !d.replay || !d.plan)
    throw std::invalid_argument("run figures: the model, the replay and the plan are needed");
  const int nv = d.model->nv;
  const size_t feet = d.feet.size();
  for (size_t k = 0; k < d.replay->samples.size(); ++k) {
    const mj::ReplaySample& s = d.replay->samples[k];
    const auto where = [&] { return "run figures: replay sample " + std::to_string(k) + ": "; };
    for (const VecX* v : {&s.qPlan, &s.vPlan, &s.q, &s.v, &s.tauFeedforward, &s.tauApplied})
      if (v->size() != nv)
        throw std::invalid_argument(where() + "a state or torque vector of dim " +
                                    std::to_string(v->size()) +
                                    ", the model has nv = " + std::to_string(nv));
    if (s.tauActuatorModel.size() != 0 && s.tauActuatorModel.size() != nv)
      throw std::invalid_argument(where() + "tauActuatorModel is not of dim nv");
    if (s.footContact.size() != feet || s.footPlanned.size() != feet ||
        s.footForce.size() != feet || (!s.footCop.empty() && s.footCop.size() != feet))
      throw std::invalid_argument(where() + "the foot vectors are not one per foot (" +
                                  std::to_string(feet) + " feet)");
  }
  if (d.torqueLower.size() != d.torqueUpper.size() ||
      (d.torqueLower.size() != 0 && d.torqueLower.size() != nv))
    throw std::invalid_argument("run figures: the torque limits are not of dim nv");
  if (d.plan->phases.empty()) throw std::invalid_argument("run figures: the plan has no phases");
  checkPlanMaps(d.planForces, *d.plan, "plan forces");
  checkPlanMaps(d.planCops, *d.plan, "plan centres of pressure");
  if (!d.clearance.empty() && d.clearance.size() != d.plan->phases.size())
    throw std::invalid_argument("run figures: the clearances are not one per plan phase");
  for (const FigureFoot& f : d.feet)
    if (d.model->frameIndex(f.name) < 0)
      throw std::invalid_argument("run figures: the foot '" + f.name +
                                  "' is not a frame of the model");
}

std::optional<Figure> jointPositionFigure(const RunFigureData& d) {
  return perJointComparison(d, "Joint positions: plan (dashed) and MuJoCo (solid)",
                            &mj::ReplaySample::qPlan, &mj::ReplaySample::q, false);
}

std::optional<Figure> jointVelocityFigure(const RunFigureData& d) {
  return perJointComparison(d, "Joint velocities: plan (dashed) and MuJoCo (solid)",
                            &mj::ReplaySample::vPlan, &mj::ReplaySample::v, true);
}

std::optional<Figure> trackingErrorFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  const Model& model = *d.model;
  const std::vector<int> joints = actuatedJoints(model);
  if (d.replay->samples.empty() || joints.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  Panel p = panel("", "q* − q [" + commonPositionUnit(model, joints) + "]");
  for (size_t k = 0; k < joints.size(); ++k) {
    const int i = joints[k];
    std::vector<double> e;
    for (const auto& s : d.replay->samples) e.push_back(s.qPlan[i] - s.q[i]);
    Series s{model.jointName[i], t, e};
    s.color = report::seriesColor(static_cast<int>(k));
    s.width = 1.5;
    // the palette's colours come round again past kSeriesColors: then dashed
    if (k >= static_cast<size_t>(report::kSeriesColors)) s.dashType = 2;
    p.series.push_back(std::move(s));
  }
  Figure f;
  f.title = "Tracking error q* − q (plan minus MuJoCo)";
  f.panels.push_back(std::move(p));
  return legendsBelow(std::move(f));
}

std::optional<Figure> torqueFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  const Model& model = *d.model;
  const std::vector<int> joints = actuatedJoints(model);
  if (d.replay->samples.empty() || joints.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  bool actuatorModel = false;
  for (const auto& s : d.replay->samples)
    actuatorModel = actuatorModel || (s.tauActuatorModel.size() != 0 &&
                                      s.tauActuatorModel.cwiseAbs().maxCoeff() > 0);
  Figure f;
  f.title = "Torques: planned feedforward, applied and feedback, with the drive limits";
  f.columns = columnsFor(joints.size());
  for (int i : joints) {
    std::vector<double> ff, applied, fb, act;
    for (const auto& s : d.replay->samples) {
      ff.push_back(s.tauFeedforward[i]);
      applied.push_back(s.tauApplied[i]);
      fb.push_back(s.tauApplied[i] - s.tauFeedforward[i]);
      act.push_back(s.tauActuatorModel.size() ? s.tauActuatorModel[i] : 0.0);
    }
    Panel p = panel(model.jointName[i], "τ [" + forceUnit(model, i) + "]");
    p.series.push_back(report::simulationSeries("applied (MuJoCo)", t, applied, 0));
    Series feedback{"feedback", t, fb};
    feedback.color = report::seriesColor(2);
    feedback.width = 1.5;
    p.series.push_back(std::move(feedback));
    if (actuatorModel) {
      Series a{"actuator model", t, act};
      a.color = report::seriesColor(3);
      a.width = 1.5;
      p.series.push_back(std::move(a));
    }
    p.series.push_back(report::planSeries("feedforward (plan)", t, ff));
    if (d.torqueLower.size() == model.nv) {
      bool first = true;
      for (const double limit : {d.torqueLower[i], d.torqueUpper[i]}) {
        if (!std::isfinite(limit)) continue;
        Series l{first ? "drive limit" : "", {t.front(), t.back()}, {limit, limit}};
        l.color = report::seriesColor(7);
        l.dashType = 3;
        l.width = 1.5;
        p.series.push_back(std::move(l));
        first = false;
      }
    }
    f.panels.push_back(std::move(p));
  }
  return legendsBelow(std::move(f));
}

std::optional<Figure> controlsFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  const TrajectoryPhase& first = d.plan->phases.front();
  if (first.nu() == 0) return std::nullopt;
  std::vector<double> t;
  std::vector<std::vector<double>> u(first.nu());
  for (const auto& ph : d.plan->phases) {
    if (ph.nu() != first.nu()) continue;
    for (int j = 0; j < ph.gridPoints(); ++j) {
      t.push_back(ph.times[j]);
      for (int c = 0; c < ph.nu(); ++c) u[c].push_back(ph.controls(c, j));
    }
  }
  std::vector<std::string> names = first.controlNames;
  if (names.size() != u.size()) {
    names.clear();
    for (size_t c = 0; c < u.size(); ++c) names.push_back("u" + std::to_string(c));
  }
  const std::string unit = commonPositionUnit(*d.model, actuatedJoints(*d.model));
  const std::string yLabel = d.muscles       ? "excitation u [0–1]"
                             : unit == "rad" ? "τ [N·m]"
                             : unit == "m"   ? "τ [N]"
                                             : "τ [N·m or N]";
  Panel p = panel("", yLabel);
  for (size_t c = 0; c < u.size(); ++c) {
    Series s{names[c], t, u[c]};
    s.color = report::seriesColor(static_cast<int>(c));
    if (c >= static_cast<size_t>(report::kSeriesColors)) s.dashType = 2;
    s.width = 1.5;
    p.series.push_back(std::move(s));
  }
  Figure f;
  f.title = d.muscles ? "Planned muscle excitations" : "Planned joint torques (the plan's grid)";
  f.panels.push_back(std::move(p));
  return legendsBelow(std::move(f));
}

std::optional<Figure> groundReactionFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  if (d.feet.empty() || d.planForces.empty() || d.replay->samples.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  Figure f;
  f.title = "Ground-reaction forces: plan (dashed) and MuJoCo (solid)";
  f.columns = columnsFor(d.feet.size());
  for (size_t k = 0; k < d.feet.size(); ++k) {
    std::vector<double> planN, simN, planT, simT;
    for (const auto& s : d.replay->samples) {
      const Vec3 fp = plannedForce(d, d.feet[k].name, s.t);
      const Vec3& fs = s.footForce[k];
      planN.push_back(fp.z());
      simN.push_back(fs.z());
      planT.push_back(fp.head<2>().norm());
      simT.push_back(fs.head<2>().norm());
    }
    Panel p = panel(d.feet[k].name, "force [N]");
    p.series.push_back(report::simulationSeries("normal f_z, MuJoCo", t, simN, 0));
    p.series.push_back(report::simulationSeries("tangential |f_xy|, MuJoCo", t, simT, 3));
    p.series.push_back(report::planSeries("normal f_z, plan", t, planN, 0));
    p.series.push_back(report::planSeries("tangential |f_xy|, plan", t, planT, 3));
    f.panels.push_back(std::move(p));
  }
  return legendsBelow(std::move(f));
}

std::optional<Figure> gaitDiagramFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  if (d.feet.empty() || d.replay->samples.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  Panel p = panel("", "foot");
  const size_t n = d.feet.size();
  for (size_t k = 0; k < n; ++k) {
    // the first foot on top
    const double row = static_cast<double>(n - k);
    std::vector<double> planned, contact;
    for (const auto& s : d.replay->samples) {
      planned.push_back(s.footPlanned[k] ? row + 0.17 : kNaN);
      contact.push_back(s.footContact[k] ? row - 0.17 : kNaN);
    }
    p.yTics.push_back({row, d.feet[k].name});
    // a foot that is never in stance has no bar: a series needs a finite point
    if (std::any_of(planned.begin(), planned.end(), [](double y) { return std::isfinite(y); })) {
      Series s{k == 0 ? "plan: stance" : "", t, planned};
      s.color = report::planColor(0);
      s.width = 7.0;
      p.series.push_back(std::move(s));
    }
    if (std::any_of(contact.begin(), contact.end(), [](double y) { return std::isfinite(y); })) {
      Series s{k == 0 ? "MuJoCo: on the floor" : "", t, contact};
      s.color = report::seriesColor(1);
      s.width = 7.0;
      p.series.push_back(std::move(s));
    }
  }
  if (p.series.empty()) return std::nullopt;
  p.yMin = 0.4;
  p.yMax = static_cast<double>(n) + 0.6;
  p.grid = false;
  Figure f;
  f.title = "Gait diagram: planned stance (upper bar) and MuJoCo contact (lower bar) per foot";
  f.panels.push_back(std::move(p));
  return legendsBelow(std::move(f));
}

std::optional<Figure> footHeightFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  if (d.feet.empty() || d.replay->samples.empty()) return std::nullopt;
  const Model& model = *d.model;
  const std::vector<double> t = sampleTimes(*d.replay);
  const size_t n = d.feet.size();
  std::vector<int> frame(n);
  for (size_t k = 0; k < n; ++k) frame[k] = model.frameIndex(d.feet[k].name);
  std::vector<std::vector<double>> plan(n), sim(n), bound(n);
  Data data(model);
  for (const auto& s : d.replay->samples) {
    forwardKinematics(model, data, s.qPlan);
    for (size_t k = 0; k < n; ++k)
      plan[k].push_back(framePlacement(model, data, frame[k]).p.z() - d.feet[k].radius);
    forwardKinematics(model, data, s.q);
    for (size_t k = 0; k < n; ++k)
      sim[k].push_back(framePlacement(model, data, frame[k]).p.z() - d.feet[k].radius);
    // the clearance bound where the plan's phase has the foot in swing
    const double tc = cycleTime(d, s.t);
    const int ph = phaseIndex(*d.plan, tc);
    const TrajectoryPhase& phase = d.plan->phases[ph];
    const SwingClearance c =
        static_cast<size_t>(ph) < d.clearance.size() ? d.clearance[ph] : SwingClearance{};
    for (size_t k = 0; k < n; ++k) {
      const bool stance = std::find(phase.contacts.begin(), phase.contacts.end(), d.feet[k].name) !=
                          phase.contacts.end();
      double h = kNaN;
      if (c.active && !stance && phase.duration() > 0) {
        const double sine = std::sin(M_PI * (tc - phase.times.front()) / phase.duration());
        h = c.height * sine - c.margin * (1.0 - sine);
      }
      bound[k].push_back(h);
    }
  }
  Figure f;
  f.title = "Foot heights above the floor: plan (dashed), MuJoCo (solid), swing clearance";
  f.columns = columnsFor(n);
  for (size_t k = 0; k < n; ++k) {
    Panel p =
        panel(d.feet[k].name, d.feet[k].flat ? "sole height [m]" : "sphere bottom height [m]");
    // the bound first, then MuJoCo, and the plan on top (it rides on the bound where the
    // clearance is active)
    if (std::any_of(bound[k].begin(), bound[k].end(), [](double y) { return std::isfinite(y); })) {
      Series b{"clearance bound", t, bound[k]};
      b.color = report::seriesColor(3);
      b.dashType = 3;
      b.width = 3.0;
      p.series.push_back(std::move(b));
    }
    p.series.push_back(report::simulationSeries("MuJoCo", t, sim[k]));
    p.series.push_back(report::planSeries("plan", t, plan[k]));
    f.panels.push_back(std::move(p));
  }
  return legendsBelow(std::move(f));
}

std::optional<Figure> baseDriftFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  const Model& model = *d.model;
  if (!model.floatingBase || model.nv < 6 || d.replay->samples.empty()) return std::nullopt;
  const std::vector<double> t = sampleTimes(*d.replay);
  Panel pos = panel("Position drift p − p* (MuJoCo minus plan)", "drift [m]");
  Panel rot = panel("Orientation error (MuJoCo minus plan)", "angle [deg]");
  for (int i = 0; i < 3; ++i) {
    std::vector<double> dp, da;
    for (const auto& s : d.replay->samples) {
      dp.push_back(s.q[i] - s.qPlan[i]);
      // wrapped to (−180°, 180°]
      da.push_back(std::remainder(s.q[3 + i] - s.qPlan[3 + i], 2 * M_PI) * kDeg);
    }
    pos.series.push_back(report::simulationSeries(model.jointName[i], t, dp, i));
    rot.series.push_back(report::simulationSeries(model.jointName[3 + i], t, da, i));
  }
  std::vector<double> angle;
  for (const auto& s : d.replay->samples)
    angle.push_back(mj::baseOrientationError(s.qPlan, s.q) * kDeg);
  Series a{"rotation angle between them", t, angle};
  a.color = report::seriesColor(10);
  a.width = 1.5;
  a.dashType = 4;
  rot.series.push_back(std::move(a));
  Figure f;
  f.title = "Floating base: drift and orientation error against the plan";
  f.panels = {pos, rot};
  return legendsBelow(std::move(f));
}

std::optional<Figure> copFigure(const RunFigureData& d) {
  checkRunFigureData(d);
  if (d.planCops.empty() || d.replay->samples.empty()) return std::nullopt;
  const Model& model = *d.model;
  Data data(model);
  const int nv = model.nv;
  const double loaded = loadedForce(d);
  Figure f;
  f.title = "Centre of pressure in the sole's frame: plan and MuJoCo, within the sole";
  for (size_t k = 0; k < d.feet.size(); ++k) {
    const FigureFoot& foot = d.feet[k];
    if (!foot.flat || !(foot.length > 0) || !(foot.width > 0)) continue;
    const int frame = model.frameIndex(foot.name);
    std::vector<double> px, py, sx, sy;
    for (size_t p = 0; p < d.planCops.size(); ++p) {
      const auto it = d.planCops[p].find(foot.name);
      if (it == d.planCops[p].end()) continue;
      for (size_t j = 0; j < it->second.size(); ++j) {
        forwardKinematics(model, data,
                          d.plan->phases[p].states.col(static_cast<Eigen::Index>(j)).head(nv));
        const Vec3 c = framePlacement(model, data, frame).inverse().actPoint(it->second[j]);
        px.push_back(c.x());
        py.push_back(c.y());
      }
    }
    for (const auto& s : d.replay->samples) {
      if (s.footCop.empty() || !s.footCop[k].allFinite() || !(s.footForce[k].z() > loaded))
        continue;
      forwardKinematics(model, data, s.q);
      const Vec3 c = framePlacement(model, data, frame).inverse().actPoint(s.footCop[k]);
      sx.push_back(c.x());
      sy.push_back(c.y());
    }
    if (px.empty() && sx.empty()) continue;
    const double hx = 0.5 * foot.length, hy = 0.5 * foot.width;
    Panel p;
    p.title = foot.name;
    p.xLabel = "x along the sole [m]";
    p.yLabel = "y across the sole [m]";
    Series sole{"sole", {-hx, hx, hx, -hx, -hx}, {-hy, -hy, hy, hy, -hy}};
    sole.color = "#000000";
    sole.width = 1.5;
    p.series.push_back(std::move(sole));
    if (!sx.empty()) {
      Series s = report::simulationSeries("MuJoCo (loaded samples)", sx, sy);
      s.style = Series::Style::Points;
      s.width = 1.0;
      p.series.push_back(std::move(s));
    }
    if (!px.empty()) {
      Series s = report::planSeries("plan (grid points)", px, py, 0);
      s.style = Series::Style::Points;
      s.dashed = false;
      s.width = 1.0;
      p.series.push_back(std::move(s));
    }
    p.xMin = -1.2 * hx;
    p.xMax = 1.2 * hx;
    p.yMin = -1.3 * hy;
    p.yMax = 1.3 * hy;
    f.panels.push_back(std::move(p));
  }
  if (f.panels.empty()) return std::nullopt;
  f.columns = static_cast<int>(std::min<size_t>(2, f.panels.size()));
  return legendsBelow(std::move(f));
}

RunFigureData runFigureData(const mj::SolutionReplayInput& input, const mj::SolutionReplay& replay,
                            const mjModel* m, const std::string& scenarioFile) {
  RunFigureData d;
  d.model = input.model.get();
  d.muscles = input.muscles.get();
  d.replay = &replay.result;
  d.plan = &input.trajectory;
  d.planForces = input.planForces;
  d.planCops = input.planCops;
  const mj::ReplaySetup setup = mj::replaySetup(input, {});
  d.period = setup.period;
  const scenario::Scenario sc = scenario::loadScenario(scenarioFile);
  for (const std::string& geom : setup.replay.footGeoms) {
    FigureFoot foot;
    foot.name = geom;
    if (const scenario::ContactSpec* c = sc.contact(geom)) {
      foot.flat = c->type == scenario::ContactSpec::Type::Flat;
      foot.radius = foot.flat ? 0.0 : c->radius;
      foot.length = c->length;
      foot.width = c->width;
    }
    d.feet.push_back(foot);
  }
  // the clearance of each plan phase: its scenario phase's (mirror images as their originals)
  bool anyClearance = false;
  std::vector<SwingClearance> clearance;
  for (const auto& ph : input.trajectory.phases) {
    std::string name = ph.name;
    const std::string mirror = "_mirror";
    if (name.size() > mirror.size() &&
        name.compare(name.size() - mirror.size(), mirror.size(), mirror) == 0)
      name.resize(name.size() - mirror.size());
    SwingClearance c;
    for (const auto& sp : sc.phases)
      if (sp.name == name && sp.constraints.clearanceHeight) {
        c.active = true;
        c.height = *sp.constraints.clearanceHeight;
        c.margin = sp.constraints.clearanceMargin.value_or(0.0);
      }
    anyClearance = anyClearance || c.active;
    clearance.push_back(c);
  }
  if (anyClearance) d.clearance = clearance;
  // the drive limits: the motors' ctrlrange, which the replay clamps to
  const Model& model = *input.model;
  d.torqueLower = VecX::Constant(model.nv, -HUGE_VAL);
  d.torqueUpper = VecX::Constant(model.nv, HUGE_VAL);
  for (int i = 0; i < model.nv && m; ++i) {
    if (!model.actuated[i]) continue;
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, model.jointName[i].c_str());
    if (a < 0 || !m->actuator_ctrllimited[a]) continue;
    const double lo = m->actuator_ctrlrange[2 * a], hi = m->actuator_ctrlrange[2 * a + 1];
    if (lo > -kOpenCtrl) d.torqueLower[i] = lo;
    if (hi < kOpenCtrl) d.torqueUpper[i] = hi;
  }
  return d;
}

std::vector<report::FigureRef> writeRunFigures(const fs::path& dir, const RunFigureData& data) {
  checkRunFigureData(data);
  // a long replay is drawn from every k-th sample (and the last), at most kPlotSamples: the
  // figures stay small files and gnuplot quick, at a time resolution finer than a pixel
  mj::ReplayResult thinned;
  RunFigureData d = data;
  const size_t n = data.replay->samples.size();
  if (n > kPlotSamples) {
    const size_t stride = (n + kPlotSamples - 1) / kPlotSamples;
    for (size_t k = 0; k < n; k += stride) thinned.samples.push_back(data.replay->samples[k]);
    if ((n - 1) % stride != 0) thinned.samples.push_back(data.replay->samples.back());
    thinned.metrics = data.replay->metrics;
    d.replay = &thinned;
  }
  createDirectories(dir.string());
  std::vector<report::FigureRef> refs;
  const auto add = [&](const std::string& name, const std::optional<Figure>& fig,
                       const std::string& caption) {
    if (!fig) return;
    report::FigureOptions o;
    const int cols = std::min<int>(fig->columns, static_cast<int>(fig->panels.size()));
    o.width = cols >= 3 ? 1500 : cols == 2 ? 1200 : 1000;
    o.heightPerRow = fig->panels.size() > 4 ? 300 : 380;
    report::plotFigure((dir / name).string(), *fig, o);
    refs.push_back({"figures/" + name + ".png", caption});
  };
  add("joints", jointPositionFigure(d), "Joint positions, the plan against the MuJoCo replay");
  add("joint_velocities", jointVelocityFigure(d),
      "Joint velocities, the plan against the MuJoCo replay");
  add("tracking_error", trackingErrorFigure(d), "Tracking error q* − q of each joint over time");
  add("torques", torqueFigure(d),
      "Joint torques: the plan's feedforward, the torque applied in MuJoCo and its feedback part, "
      "with the drive limits the replay clamps to");
  add("controls", controlsFigure(d), "The plan's controls on its grid");
  add("ground_reaction_forces", groundReactionFigure(d),
      "Ground-reaction forces per contact (normal and tangential), the plan against MuJoCo");
  add("gait_diagram", gaitDiagramFigure(d),
      "Gait diagram: the plan's stance and MuJoCo's floor contact per foot over time");
  add("foot_heights", footHeightFigure(d),
      "Foot heights above the floor, the plan against MuJoCo, with the swing clearance bound");
  add("base_drift", baseDriftFigure(d),
      "Floating base: position drift and orientation error of MuJoCo against the plan");
  add("cop", copFigure(d),
      "Centre of pressure within each sole, in the sole's frame: the plan and MuJoCo");
  // the paper's figures for muscle models (the kick)
  const MuscleModel* muscles = d.muscles;
  const Model& model = *d.model;
  if (muscles) {
    const TrajectoryPhase& ph = d.plan->phases.front();
    add("fig1_force_velocity", report::paperForceVelocity(), "Fig. 1: force–velocity relation");
    add("fig2_tension_length", report::paperTensionLength(muscles->c1, muscles->c2),
        "Fig. 2: tension–length relation");
    add("fig3_activation", report::paperActivationDynamics(muscles->b1, muscles->b2, muscles->b3),
        "Fig. 3: activation dynamics");
    const int hip = model.jointIndex("hip"), knee = model.jointIndex("knee");
    if (hip >= 0 && knee >= 0 && ph.nx() >= 2 * model.nv + muscles->size() &&
        !d.replay->samples.empty()) {
      std::vector<double> hipPlan, kneePlan, hipSim, kneeSim;
      for (int j = 0; j < ph.gridPoints(); ++j) {
        hipPlan.push_back(ph.states(hip, j));
        kneePlan.push_back(ph.states(knee, j));
      }
      for (const auto& s : d.replay->samples) {
        hipSim.push_back(s.q[hip]);
        kneeSim.push_back(s.q[knee]);
      }
      add("fig10_kick_angles",
          report::paperKickAngles(ph.times, hipPlan, kneePlan, sampleTimes(*d.replay), hipSim,
                                  kneeSim),
          "Fig. 10: hip and knee angles of the kick");
      std::vector<std::string> names;
      std::vector<std::vector<double>> u(muscles->size()), gamma(muscles->size());
      for (int m = 0; m < muscles->size(); ++m) {
        names.push_back(muscles->muscles[m].name);
        for (int j = 0; j < ph.gridPoints(); ++j) {
          u[m].push_back(ph.controls(m, j));
          gamma[m].push_back(ph.states(2 * model.nv + m, j));
        }
      }
      add("fig11_excitation_calcium", report::paperExcitationCalcium(names, ph.times, u, gamma),
          "Fig. 11: muscle excitations and calcium concentrations");
    }
  }
  return refs;
}

}  // namespace colloco::cli
