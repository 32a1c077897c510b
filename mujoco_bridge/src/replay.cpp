#include "colloco/mujoco/replay.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>

#include "colloco/model/actuators.hpp"
#include "colloco/mujoco/mjcf.hpp"

namespace colloco::mj {

namespace {

// World orientation of the floating base from yaw, pitch, roll: Rz Ry Rx (model.hpp's order).
Mat3 baseRotation(const VecX& q) {
  return (Eigen::AngleAxisd(q[3], Vec3::UnitZ()) * Eigen::AngleAxisd(q[4], Vec3::UnitY()) *
          Eigen::AngleAxisd(q[5], Vec3::UnitX()))
      .toRotationMatrix();
}

// Angle of the relative rotation Aᵀ B, robust near 0 and π.
double rotationAngle(const Mat3& A, const Mat3& B) {
  const Mat3 R = A.transpose() * B;
  const Vec3 axisSin(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * axisSin.norm(), 0.5 * (R.trace() - 1.0));
}

}  // namespace

double baseOrientationError(const VecX& qPlan, const VecX& q) {
  return rotationAngle(baseRotation(qPlan), baseRotation(q));
}

Reference periodicReference(Reference oneCycle, double startTime, double period, VecX shift) {
  if (!(period > 0.0)) throw std::invalid_argument("replay: a cycle period must be > 0");
  return [oneCycle = std::move(oneCycle), startTime, period, shift = std::move(shift)](
             double t, VecX& q, VecX& v, VecX& uff) {
    const double c = std::max(0.0, std::floor((t - startTime) / period));
    oneCycle(t - c * period, q, v, uff);
    if (shift.size() != q.size())
      throw std::invalid_argument("replay: the cycle shift must have dim nv");
    q += c * shift;
  };
}

Replayer::Replayer(const Model& model, const mjModel* m) : model_(model), m_(m) {
  if (!m) throw std::invalid_argument("replay: no MuJoCo model");
  for (int i = 0; i < model.nv; ++i) {
    const int j = mj_name2id(m, mjOBJ_JOINT, model.jointName[i].c_str());
    if (j < 0 || (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE))
      throw std::invalid_argument("replay: MuJoCo model lacks hinge/slide joint '" +
                                  model.jointName[i] + "'");
    qposAdr_.push_back(m->jnt_qposadr[j]);
    dofAdr_.push_back(m->jnt_dofadr[j]);
    int actuator = -1;
    if (model.actuated[i]) {
      actuator = mj_name2id(m, mjOBJ_ACTUATOR, model.jointName[i].c_str());
      if (actuator < 0 || m->actuator_trntype[actuator] != mjTRN_JOINT ||
          m->actuator_trnid[2 * actuator] != j)
        throw std::invalid_argument("replay: MuJoCo model lacks a motor on joint '" +
                                    model.jointName[i] + "'");
    }
    actuatorOf_.push_back(actuator);
  }
}

void Replayer::readState(const mjData* d, VecX& q, VecX& v) const {
  q.resize(model_.nv);
  v.resize(model_.nv);
  for (int i = 0; i < model_.nv; ++i) {
    q[i] = d->qpos[qposAdr_[i]];
    v[i] = d->qvel[dofAdr_[i]];
  }
}

void Replayer::writeState(mjData* d, const VecX& q, const VecX& v) const {
  if (q.size() != model_.nv || v.size() != model_.nv)
    throw std::invalid_argument("replay: state of wrong dimension");
  // coordinates of other bodies (e.g. a free ball) at their rest pose, at rest
  mju_copy(d->qpos, m_->qpos0, m_->nq);
  mju_zero(d->qvel, m_->nv);
  for (int i = 0; i < model_.nv; ++i) {
    d->qpos[qposAdr_[i]] = q[i];
    d->qvel[dofAdr_[i]] = v[i];
  }
}

ReplayResult Replayer::run(const Reference& reference, const ReplayOptions& opt) const {
  const int nv = model_.nv;
  const double dt = m_->opt.timestep;
  if (!(opt.controlRate > 0.0) || !(opt.duration >= 0.0))
    throw std::invalid_argument("replay: control rate must be > 0 and duration >= 0");
  const double period = 1.0 / opt.controlRate;
  const long stepsPerControl = std::lround(period / dt);
  if (stepsPerControl < 1 || std::abs(stepsPerControl * dt - period) > 1e-9 * period)
    throw std::invalid_argument("replay: the control period " + std::to_string(period) +
                                " s is not a whole number of MuJoCo steps of " +
                                std::to_string(dt) + " s");
  const double controlPeriod = stepsPerControl * dt;
  const long controls = std::lround(opt.duration / controlPeriod);
  const auto gain = [&](const VecX& g, double fallback, int i) {
    if (opt.openLoop) return 0.0;
    if (g.size() == 0) return fallback;
    if (g.size() != nv) throw std::invalid_argument("replay: gains must have dim nv");
    return g[i];
  };
  const int floor = mj_name2id(m_, mjOBJ_GEOM, opt.floorGeom.c_str());
  const int ballBody = mj_name2id(m_, mjOBJ_BODY, kBallBody);  // -1: no ball
  std::vector<int> feet;
  for (const std::string& name : opt.footGeoms) {
    const int g = mj_name2id(m_, mjOBJ_GEOM, name.c_str());
    if (g < 0) throw std::invalid_argument("replay: no geom named '" + name + "'");
    feet.push_back(g);
  }

  const long delaySteps = std::lround(opt.latency / dt);
  if (!(opt.latency >= 0.0) || std::abs(delaySteps * dt - opt.latency) > 1e-9 * (dt + opt.latency))
    throw std::invalid_argument("replay: the latency " + std::to_string(opt.latency) +
                                " s is not a whole number >= 0 of MuJoCo steps of " +
                                std::to_string(dt) + " s");
  if (!(opt.commandLatency >= 0.0) || !std::isfinite(opt.commandLatency))
    throw std::invalid_argument("replay: the command latency must be finite and >= 0");
  if (!(opt.positionNoise >= 0.0) || !(opt.velocityNoise >= 0.0))
    throw std::invalid_argument("replay: sensor noise must be >= 0");
  const auto bound = [&](const VecX& b, int i, double fallback) {
    if (b.size() == 0) return fallback;
    if (b.size() != nv) throw std::invalid_argument("replay: torque bounds must have dim nv");
    return b[i];
  };
  VecX kpv(nv), kdv(nv), tauLo(nv), tauHi(nv);
  for (int i = 0; i < nv; ++i) {
    kpv[i] = gain(opt.kp, opt.kpDefault, i);
    kdv[i] = gain(opt.kd, opt.kdDefault, i);
    tauLo[i] = bound(opt.torqueLower, i, -model_.effortLimit[i]);
    tauHi[i] = bound(opt.torqueUpper, i, model_.effortLimit[i]);
  }

  struct PushAt {
    int body;
    double t0, t1;
    Vec3 f;
  };
  std::vector<PushAt> pushes;
  for (const Push& p : opt.pushes) {
    const int b = mj_name2id(m_, mjOBJ_BODY, p.body.c_str());
    if (b < 0) throw std::invalid_argument("replay: no body named '" + p.body + "' to push");
    if (!(p.duration >= 0.0) || !std::isfinite(p.time) || !p.force.allFinite())
      throw std::invalid_argument("replay: a push needs a finite time, force and duration >= 0");
    pushes.push_back({b, p.time, p.time + p.duration, p.force});
  }
  const auto offset = [&](const VecX& o, const char* what) {
    if (o.size() != 0 && o.size() != nv)
      throw std::invalid_argument(std::string("replay: the initial ") + what +
                                  " offset must have dim nv");
    return o.size() == nv;
  };
  const bool offsetQ = offset(opt.initialPositionOffset, "position");
  const bool offsetV = offset(opt.initialVelocityOffset, "velocity");

  DataPtr data = makeData(m_);
  mjData* d = data.get();
  mj_resetData(m_, d);
  VecX qPlan(nv), vPlan(nv), uff(nv), q(nv), v(nv), tau(nv), ff(nv);
  // the command the drives act on: the plan at t − commandLatency (the plan itself without one)
  VecX qCmd(nv), vCmd(nv), uCmd(nv);
  VecX qs(nv), vs(nv), qm(nv), vm(nv), qHeld(nv), tauAct = VecX::Zero(nv), activation;
  reference(opt.startTime, qPlan, vPlan, uff);
  if (qPlan.size() != nv || vPlan.size() != nv)
    throw std::invalid_argument("replay: the reference returned vectors of wrong dimension");
  q = qPlan;
  v = vPlan;
  if (offsetQ) q += opt.initialPositionOffset;
  if (offsetV) v += opt.initialVelocityOffset;
  writeState(d, q, v);
  d->time = opt.startTime;
  mj_forward(m_, d);
  if (opt.actuatorModel) opt.actuatorModel->reset(opt.startTime, q, v);

  // the sensor: the last delaySteps + 1 states (a ring), with seeded noise on what is read
  std::vector<VecX> pastQ(static_cast<size_t>(delaySteps + 1), q);
  std::vector<VecX> pastV(static_cast<size_t>(delaySteps + 1), v);
  long stepCount = 0;
  std::mt19937 rng(opt.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  const auto record = [&](const VecX& qNow, const VecX& vNow) {
    const size_t slot = static_cast<size_t>(stepCount % (delaySteps + 1));
    pastQ[slot] = qNow;
    pastV[slot] = vNow;
  };
  const auto measure = [&]() {
    // the state delaySteps steps ago (the start state until then)
    const long age = std::min(stepCount, delaySteps);
    const size_t slot = static_cast<size_t>((stepCount - age) % (delaySteps + 1));
    qm = pastQ[slot];
    vm = pastV[slot];
    if (opt.positionNoise > 0.0)
      for (int i = 0; i < nv; ++i) qm[i] += opt.positionNoise * normal(rng);
    if (opt.velocityNoise > 0.0)
      for (int i = 0; i < nv; ++i) vm[i] += opt.velocityNoise * normal(rng);
  };
  long saturated = 0, evaluations = 0, feedforwardOutside = 0;
  // τ on the actuated joints from the held reference and the measured state; vTrue: the joint
  // speeds that set the drive's torque-speed interval
  const auto control = [&](const VecX& vTrue) {
    for (int i = 0; i < nv; ++i) {
      if (actuatorOf_[i] < 0) continue;
      double u = uCmd[i] + kpv[i] * (qCmd[i] - qm[i]) + kdv[i] * (vCmd[i] - vm[i]);
      if (opt.saturate) {
        double lo, hi;
        torqueSpeedBounds(model_, i, vTrue[i], lo, hi);
        lo = std::max(lo, tauLo[i]);
        hi = std::min(hi, tauHi[i]);
        // the plan's own torque is outside what the drive gives at the plan's own speed
        // (round-off aside)
        double planLo, planHi;
        torqueSpeedBounds(model_, i, vCmd[i], planLo, planHi);
        planLo = std::max(planLo, tauLo[i]);
        planHi = std::min(planHi, tauHi[i]);
        // 0.1 % of the drive's range: the solver's constraint tolerance, not an excess
        const double range = std::isfinite(planHi - planLo) ? planHi - planLo : std::abs(uCmd[i]);
        const double slack = 1e-3 * range + 1e-12;
        if (uCmd[i] > planHi + slack || uCmd[i] < planLo - slack) ++feedforwardOutside;
        if (u > hi || u < lo) {
          u = std::clamp(u, lo, std::max(lo, hi));
          ++saturated;
        }
      }
      tau[i] = u;
      ++evaluations;
    }
  };

  ReplayResult result;
  ReplayMetrics& met = result.metrics;
  met.hasBase = model_.floatingBase;
  met.hasContactSchedule = static_cast<bool>(opt.plannedStance);
  const size_t nFeet = feet.size();
  // set-up: every buffer the loop writes is sized here, so that the loop does not allocate
  if (opt.actuatorModel) opt.actuatorModel->activations(activation);  // sized once
  if (opt.recordSamples) {
    const VecX zero = VecX::Zero(nv);
    result.samples.assign(
        static_cast<size_t>(controls + 1),
        ReplaySample{0.0, zero, zero, zero, zero, zero, zero, zero, activation,
                     std::vector<bool>(nFeet, false), std::vector<bool>(nFeet, false),
                     std::vector<Vec3>(nFeet, Vec3::Zero()),
                     std::vector<Vec3>(nFeet, Vec3::Zero())});
  }
  std::vector<bool> touching(nFeet, false), planned(nFeet, false), prevOk(nFeet, false);
  std::vector<long> agree(nFeet, 0), stance(nFeet, 0), plannedCount(nFeet, 0);
  std::vector<double> slip(nFeet, 0.0);
  std::vector<Vec3> prevPos(nFeet, Vec3::Zero()), footForce(nFeet, Vec3::Zero());
  std::vector<Vec3> copMoment(nFeet, Vec3::Zero());  // Σ f_n p over a foot's contacts
  std::vector<double> normalSum(nFeet, 0.0);         // Σ f_n
  VecX sumSq = VecX::Zero(nv), maxErr = VecX::Zero(nv);
  double basePosSq = 0, baseRotSq = 0, fbSq = 0, ffSq = 0, ctrlSq = 0, actSq = 0;
  long actuatedSamples = 0;
  double planX0 = 0, simX0 = 0, planX1 = 0, simX1 = 0;
  for (long k = 0; k <= controls; ++k) {
    const double t = opt.startTime + k * controlPeriod;
    readState(d, q, v);
    reference(t, qPlan, vPlan, uff);
    if (qPlan.size() != nv || vPlan.size() != nv || uff.size() != nv)
      throw std::invalid_argument("replay: the reference returned vectors of wrong dimension");
    if (opt.commandLatency > 0.0) {
      reference(std::max(opt.startTime, t - opt.commandLatency), qCmd, vCmd, uCmd);
    } else {
      qCmd = qPlan;
      vCmd = vPlan;
      uCmd = uff;
    }

    // the controller at the control instant (the held command without a servo)
    if (k == 0) record(q, v);
    measure();
    ff.setZero();
    tau.setZero();
    for (int i = 0; i < nv; ++i)
      if (actuatorOf_[i] >= 0) ff[i] = uCmd[i];
    control(v);
    for (int i = 0; i < nv; ++i) {
      if (actuatorOf_[i] < 0) continue;
      ++actuatedSamples;
      const double e = qPlan[i] - q[i];
      sumSq[i] += e * e;
      maxErr[i] = std::max(maxErr[i], std::abs(e));
    }

    // base tracking and the fall verdict
    if (met.hasBase) {
      const double pe = (qPlan.head<3>() - q.head<3>()).norm();
      const double re = baseOrientationError(qPlan, q);
      basePosSq += pe * pe;
      baseRotSq += re * re;
      met.basePositionMax = std::max(met.basePositionMax, pe);
      met.baseOrientationMax = std::max(met.baseOrientationMax, re);
      if (k == 0) planX0 = qPlan[0], simX0 = q[0];
      planX1 = qPlan[0];
      simX1 = q[0];
      if (!met.fell && q[2] < opt.fallHeight) met.fell = true, met.fellAt = t;
    }
    std::fill(touching.begin(), touching.end(), false);
    std::fill(footForce.begin(), footForce.end(), Vec3::Zero());
    std::fill(copMoment.begin(), copMoment.end(), Vec3::Zero());
    std::fill(normalSum.begin(), normalSum.end(), 0.0);
    for (int c = 0; c < d->ncon; ++c) {
      const int g1 = d->contact[c].geom1, g2 = d->contact[c].geom2;
      if (floor < 0 || (g1 != floor && g2 != floor)) continue;
      const int other = g1 == floor ? g2 : g1;
      if (m_->geom_bodyid[other] == ballBody) continue;  // a struck ball may land: not the robot
      const auto it = std::find(feet.begin(), feet.end(), other);
      if (it != feet.end()) {
        touching[it - feet.begin()] = true;
        // mj_contactForce: geom1's force on geom2 in the contact frame (rows: normal, tangents)
        mjtNum f6[6];
        mj_contactForce(m_, d, c, f6);
        const mjtNum* R = d->contact[c].frame;
        Vec3 fw(0, 0, 0);
        for (int r = 0; r < 3; ++r) fw += f6[r] * Vec3(R[3 * r], R[3 * r + 1], R[3 * r + 2]);
        footForce[it - feet.begin()] += other == g2 ? fw : Vec3(-fw);
        const mjtNum* pos = d->contact[c].pos;
        copMoment[it - feet.begin()] += f6[0] * Vec3(pos[0], pos[1], pos[2]);
        normalSum[it - feet.begin()] += f6[0];
      } else if (!met.fell) {
        met.fell = true;
        met.fellAt = t;
      }
    }
    // contact schedule and slip: travel between consecutive samples both in planned and actual
    // stance
    for (size_t f = 0; f < nFeet; ++f) {
      planned[f] = opt.plannedStance ? opt.plannedStance(t, static_cast<int>(f)) : false;
      agree[f] += planned[f] == touching[f];
      stance[f] += touching[f];
      plannedCount[f] += planned[f];
      const Vec3 pos(d->geom_xpos[3 * feet[f]], d->geom_xpos[3 * feet[f] + 1],
                     d->geom_xpos[3 * feet[f] + 2]);
      const bool ok = touching[f] && (planned[f] || !opt.plannedStance);
      if (ok && prevOk[f]) slip[f] += (pos - prevPos[f]).head<2>().norm();
      prevOk[f] = ok;
      prevPos[f] = pos;
    }

    // the actuator model's forces over the coming period (computed in the step loop below);
    // the last sample keeps the previous period's value
    if (opt.actuatorModel && opt.recordSamples) opt.actuatorModel->activations(activation);
    if (opt.actuatorModel && k < controls) {
      opt.actuatorModel->step(t, dt, q, v, tauAct);
      for (int i = 0; i < nv; ++i) d->qfrc_applied[dofAdr_[i]] = tauAct[i];
    }
    for (int i = 0; i < nv; ++i) {
      if (actuatorOf_[i] < 0) continue;
      const double fb = tau[i] - ff[i];
      fbSq += fb * fb;
      const double f0 = ff[i] + tauAct[i];
      ffSq += f0 * f0;
      ctrlSq += tau[i] * tau[i];
      actSq += tauAct[i] * tauAct[i];
    }
    if (opt.recordSamples) {
      ReplaySample& s = result.samples[static_cast<size_t>(k)];
      s.t = t;
      s.qPlan = qPlan;
      s.vPlan = vPlan;
      s.q = q;
      s.v = v;
      s.tauFeedforward = ff;
      s.tauApplied = tau;
      s.tauActuatorModel = tauAct;
      s.activation = activation;
      s.footContact = touching;
      s.footPlanned = planned;
      s.footForce = footForce;
      for (size_t f = 0; f < nFeet; ++f)
        s.footCop[f] =
            normalSum[f] > 0.0 ? Vec3(copMoment[f] / normalSum[f]) : Vec3::Constant(std::nan(""));
    }
    ++met.samples;
    if (k == controls) break;

    qHeld = qCmd;
    // MuJoCo integrates over the period with the reference held; the servo closes the loop and
    // the actuator model runs at every MuJoCo step on MuJoCo's own state
    for (long s = 0; s < stepsPerControl; ++s) {
      if (s > 0) {  // qs, vs: the state after the previous step
        if (opt.servo) {
          // the held position reference moves on with its own velocity between updates
          for (int i = 0; i < nv; ++i) qCmd[i] = qHeld[i] + vCmd[i] * (s * dt);
          measure();
          control(vs);
        }
        if (opt.actuatorModel) {
          opt.actuatorModel->step(d->time, dt, qs, vs, tauAct);
          for (int i = 0; i < nv; ++i) d->qfrc_applied[dofAdr_[i]] = tauAct[i];
        }
      }
      for (int i = 0; i < nv; ++i) {
        if (actuatorOf_[i] >= 0) d->ctrl[actuatorOf_[i]] = tau[i];
      }
      for (const PushAt& p : pushes)
        for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * p.body + a] = 0.0;
      for (const PushAt& p : pushes)
        if (d->time >= p.t0 - 1e-12 && d->time < p.t1 - 1e-12)
          for (int a = 0; a < 3; ++a) d->xfrc_applied[6 * p.body + a] += p.f[a];
      mj_step(m_, d);
      ++stepCount;
      readState(d, qs, vs);
      record(qs, vs);
    }
  }

  const double n = static_cast<double>(met.samples);
  double totalSq = 0;
  int actuatedJoints = 0;
  for (int i = 0; i < nv; ++i) {
    if (actuatorOf_[i] < 0) continue;
    met.joints.push_back({model_.jointName[i], std::sqrt(sumSq[i] / n), maxErr[i]});
    totalSq += sumSq[i];
    met.jointMax = std::max(met.jointMax, maxErr[i]);
    ++actuatedJoints;
  }
  if (actuatedJoints > 0) met.jointRms = std::sqrt(totalSq / (n * actuatedJoints));
  if (met.hasBase) {
    met.basePositionRms = std::sqrt(basePosSq / n);
    met.baseOrientationRms = std::sqrt(baseRotSq / n);
    const double T = controls * controlPeriod;
    if (T > 0) {
      met.planForwardSpeed = (planX1 - planX0) / T;
      met.simForwardSpeed = (simX1 - simX0) / T;
      met.forwardSpeedError = met.simForwardSpeed - met.planForwardSpeed;
    }
  }
  if (opt.cyclePeriod > 0.0) {
    const double end = met.fell ? met.fellAt : opt.startTime + controls * controlPeriod;
    met.cycles = std::floor((end - opt.startTime) / opt.cyclePeriod + 1e-9);
  }
  met.feedbackRatio = ffSq > 0 ? std::sqrt(fbSq / ffSq) : (fbSq > 0 ? HUGE_VAL : 0.0);
  if (actuatedSamples > 0) {
    met.feedbackTorqueRms = std::sqrt(fbSq / actuatedSamples);
    met.controllerTorqueRms = std::sqrt(ctrlSq / actuatedSamples);
    met.actuatorModelTorqueRms = std::sqrt(actSq / actuatedSamples);
  }
  double agreementSum = 0;
  for (size_t f = 0; f < nFeet; ++f) {
    FootTracking ft;
    ft.geom = opt.footGeoms[f];
    ft.agreement = agree[f] / n;
    ft.stanceFraction = stance[f] / n;
    ft.plannedFraction = plannedCount[f] / n;
    ft.slip = slip[f];
    agreementSum += ft.agreement;
    met.footSlipMax = std::max(met.footSlipMax, ft.slip);
    met.feet.push_back(ft);
  }
  met.contactAgreement = nFeet > 0 ? agreementSum / nFeet : 0.0;
  met.saturatedFraction = evaluations > 0 ? double(saturated) / evaluations : 0.0;
  met.feedforwardOutsideFraction = evaluations > 0 ? double(feedforwardOutside) / evaluations : 0.0;
  return result;
}

}  // namespace colloco::mj
