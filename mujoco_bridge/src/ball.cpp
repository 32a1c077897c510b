#include "colloco/mujoco/ball.hpp"

#include <cmath>
#include <stdexcept>

#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/kinematics.hpp"
#include "colloco/mujoco/handle.hpp"

namespace colloco::mj {

namespace {

// The striker's shapes (strikerShapes, as the MJCF export chooses them), primitives only.
std::vector<const LinkShape*> primitiveStrikerShapes(const Model& model,
                                                     const std::string& striker) {
  const std::vector<const LinkShape*> out = strikerShapes(model, striker);
  for (const LinkShape* s : out)
    if (s->geometry.type == Geometry::Type::Mesh)
      throw std::invalid_argument("ball striker '" + striker +
                                  "': a mesh cannot strike the ball; give the link a box, "
                                  "cylinder or sphere <collision>");
  if (out.empty())
    throw std::invalid_argument("ball striker '" + striker +
                                "' has no <collision> or <visual> shape to strike with");
  return out;
}

// The point of shape `s` at world pose M farthest along unit direction d.
Vec3 supportPoint(const LinkShape& s, const SE3& M, const Vec3& d) {
  const Geometry& g = s.geometry;
  const Vec3 dl = M.R.transpose() * d;  // direction in the shape's frame
  Vec3 local = Vec3::Zero();
  switch (g.type) {
    case Geometry::Type::Box:
      for (int k = 0; k < 3; ++k) local[k] = (dl[k] >= 0 ? 0.5 : -0.5) * g.boxSize[k];
      break;
    case Geometry::Type::Cylinder: {  // axis along z
      const double radial = std::hypot(dl.x(), dl.y());
      if (radial > 1e-12) local.head<2>() = g.radius / radial * dl.head<2>();
      local.z() = (dl.z() >= 0 ? 0.5 : -0.5) * g.length;
      break;
    }
    case Geometry::Type::Sphere:
      local = g.radius * dl;
      break;
    case Geometry::Type::Mesh:
      break;  // refused by primitiveStrikerShapes
  }
  return M.actPoint(local);
}

// World position of the point fixed in native body `body` at local coordinates `local`.
Vec3 worldPoint(const Model& model, Data& data, const VecX& q, int body, const Vec3& local) {
  forwardKinematics(model, data, q);
  return body < 0 ? local : data.oMi[body].actPoint(local);
}

}  // namespace

BallPlacement placeBall(const Model& model, const BallSpec& spec, const VecX& q, const VecX& v) {
  if (q.size() != model.nq || v.size() != model.nv)
    throw std::invalid_argument("ball: state of wrong dimension");
  if (!(spec.radius > 0) || !(spec.mass > 0) || !(spec.gap >= 0))
    throw std::invalid_argument("ball: radius and mass must be > 0 and the gap >= 0");
  const int f = model.frameIndex(spec.striker);
  if (f < 0) throw std::invalid_argument("ball striker: unknown frame '" + spec.striker + "'");
  const std::vector<const LinkShape*> shapes = primitiveStrikerShapes(model, spec.striker);
  const int body = shapes.front()->body;
  Data data(model);
  // velocity of a body-fixed point: central difference of its position along q + h v (exact
  // up to O(h²) ‖v‖² curvature terms, far below the millimetre scale of the placement)
  const double h = 1e-6;
  auto velocity = [&](const Vec3& local) {
    const Vec3 a = worldPoint(model, data, q + h * v, body, local);
    const Vec3 b = worldPoint(model, data, q - h * v, body, local);
    return Vec3((a - b) / (2 * h));
  };
  forwardKinematics(model, data, q);
  const SE3 oMb = body < 0 ? SE3() : data.oMi[body];
  // start from the velocity of the shapes' centre, then move to the support point along the
  // velocity of that point until it settles
  Vec3 local = Vec3::Zero();
  for (const LinkShape* s : shapes) local += s->placement.p;
  local /= static_cast<double>(shapes.size());
  Vec3 vel = velocity(local);
  for (int iter = 0; iter < 20; ++iter) {
    if (!(vel.norm() > 1e-9))
      throw std::invalid_argument("ball striker '" + spec.striker +
                                  "' does not move at the end of the plan: nothing to strike with");
    const Vec3 d = vel.normalized();
    Vec3 best = Vec3::Zero();
    double reach = -HUGE_VAL;
    for (const LinkShape* s : shapes) {
      const Vec3 p = supportPoint(*s, oMb * s->placement, d);
      if (d.dot(p) > reach) reach = d.dot(p), best = p;
    }
    const Vec3 next = oMb.actInvPoint(best);
    const bool settled = (next - local).norm() < 1e-9;
    local = next;
    vel = velocity(local);
    if (settled) break;
  }
  BallPlacement out;
  out.strikerPoint = oMb.actPoint(local);
  out.strikerVelocity = vel;
  out.centre = out.strikerPoint + (spec.radius + spec.gap) * vel.normalized();
  return out;
}

BallOptions ballOptions(const BallSpec& spec, const BallPlacement& placement) {
  BallOptions b;
  b.enabled = true;
  b.position = placement.centre;
  b.radius = spec.radius;
  b.mass = spec.mass;
  b.striker = spec.striker;
  b.solref = spec.solref;
  return b;
}

StrikeResult simulateStrike(const Model& model, const mjModel* m, const ReplaySample& start,
                            const BallPlacement& placement, const std::string& strikerFrame,
                            double duration, double frameInterval) {
  const int ball = mj_name2id(m, mjOBJ_BODY, kBallBody);
  if (ball < 0)
    throw std::invalid_argument(std::string("strike: the MuJoCo model has no body '") + kBallBody +
                                "'");
  if (!(duration >= 0) || !(frameInterval > 0))
    throw std::invalid_argument("strike: duration must be >= 0 and the frame interval > 0");
  const int nv = model.nv;
  if (start.q.size() != nv || start.v.size() != nv || start.tauApplied.size() != nv)
    throw std::invalid_argument("strike: the start sample does not fit the model");
  const int f = model.frameIndex(strikerFrame);
  if (f < 0) throw std::invalid_argument("strike: unknown striker frame '" + strikerFrame + "'");
  const Replayer replayer(model, m);
  const DataPtr d = makeData(m);
  replayer.writeState(d.get(), start.q, start.v);
  d->time = start.t;
  // the controller's last torques on the motors, the actuator model's as applied forces
  for (int i = 0; i < nv; ++i) {
    if (!model.actuated[i]) continue;
    const int a = mj_name2id(m, mjOBJ_ACTUATOR, model.jointName[i].c_str());
    if (a >= 0) d->ctrl[a] = start.tauApplied[i];
  }
  std::vector<int> dofOf(nv);
  for (int i = 0; i < nv; ++i)
    dofOf[i] = m->jnt_dofadr[mj_name2id(m, mjOBJ_JOINT, model.jointName[i].c_str())];
  if (start.tauActuatorModel.size() == nv)
    for (int i = 0; i < nv; ++i) d->qfrc_applied[dofOf[i]] = start.tauActuatorModel[i];
  mj_forward(m, d.get());
  // the striking point, fixed on the MuJoCo body that carries the striker frame
  const int frameBody = model.frames[f].body;
  const int mjBody =
      frameBody < 0 ? 0 : mj_name2id(m, mjOBJ_BODY, model.bodyName[frameBody].c_str());
  if (mjBody < 0) throw std::invalid_argument("strike: the striker's body is not in the model");
  // the point in that body's frame, from its pose at the start
  const Mat3 R0 =
      Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * mjBody);
  const Vec3 p0(d->xpos[3 * mjBody], d->xpos[3 * mjBody + 1], d->xpos[3 * mjBody + 2]);
  const Vec3 local = R0.transpose() * (placement.strikerPoint - p0);
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m->nv));
  auto pointSpeed = [&]() {
    const Mat3 R =
        Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->xmat + 9 * mjBody);
    const Vec3 p =
        Vec3(d->xpos[3 * mjBody], d->xpos[3 * mjBody + 1], d->xpos[3 * mjBody + 2]) + R * local;
    mj_jac(m, d.get(), jacp.data(), nullptr, p.data(), mjBody);
    Vec3 vel = Vec3::Zero();
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < m->nv; ++c) vel[r] += jacp[r * m->nv + c] * d->qvel[c];
    return vel.norm();
  };
  auto ballVelocity = [&]() {
    const int dof = m->jnt_dofadr[m->body_jntadr[ball]];
    return Vec3(d->qvel[dof], d->qvel[dof + 1], d->qvel[dof + 2]);  // free joint: world linear
  };
  auto touching = [&]() {
    for (int c = 0; c < d->ncon; ++c) {
      const int b1 = m->geom_bodyid[d->contact[c].geom1], b2 = m->geom_bodyid[d->contact[c].geom2];
      if ((b1 == ball) != (b2 == ball) && (b1 == mjBody || b2 == mjBody)) return true;
    }
    return false;
  };

  StrikeResult out;
  out.footSpeed = pointSpeed();
  const int steps = static_cast<int>(std::lround(duration / m->opt.timestep));
  const int every = std::max(1, static_cast<int>(std::lround(frameInterval / m->opt.timestep)));
  auto record = [&]() {
    ReplayFrame fr;
    fr.t = d->time;
    VecX q(nv), v(nv);
    replayer.readState(d.get(), q, v);
    fr.qSim = q;
    fr.vSim = v;
    fr.tauSim = start.tauApplied;
    fr.qposMuJoCo.assign(d->qpos, d->qpos + m->nq);
    fr.activation = start.activation;
    out.frames.push_back(std::move(fr));
  };
  record();
  for (int k = 1; k <= steps; ++k) {
    // the speed before the step: a contact that begins inside a step (RK4 collides at its
    // stages) has already slowed the shoe by the step's end
    const double before = out.hit ? 0.0 : pointSpeed();
    mj_step(m, d.get());
    mj_forward(m, d.get());  // contacts of the new state
    if (touching()) {
      if (!out.hit) {
        out.hit = true;
        out.contactStart = d->time;
        out.footSpeed = before;
      }
      out.contactEnd = d->time;
      out.ballVelocity = ballVelocity();
    } else if (out.hit && d->time > out.contactEnd) {
      // separated: the launch velocity is the one at the last contact step's end
      if (out.ballVelocity.isZero(0.0) || d->time - out.contactEnd <= m->opt.timestep * 1.5)
        out.ballVelocity = ballVelocity();
    }
    if (k % every == 0) record();
  }
  if (!out.hit) out.ballVelocity = ballVelocity();
  out.ballSpeed = out.ballVelocity.norm();
  return out;
}

}  // namespace colloco::mj
