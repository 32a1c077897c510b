// Uses each installed library once: loads a shipped URDF and runs ABA and RNEA (optimizer),
// reads a shipped scenario (scenarios) and compiles the model's MJCF in MuJoCo (mujoco_bridge).
// Exit 0 when RNEA(q, v, ABA(q, v, tau)) returns tau and every step worked.
#include <cstdio>
#include <string>

#include "colloco/dynamics/aba.hpp"
#include "colloco/dynamics/data.hpp"
#include "colloco/dynamics/rnea.hpp"
#include "colloco/model/model.hpp"
#include "colloco/mujoco/handle.hpp"
#include "colloco/mujoco/mjcf.hpp"
#include "colloco/scenario/scenario.hpp"

int main(int argc, char** argv) {
  const std::string share = argc > 1 ? argv[1] : COLLOCO_MODELS_DIR "/..";
  const colloco::Model model = colloco::loadUrdf(share + "/models/kick_leg/leg.urdf");
  colloco::Data data(model);
  colloco::VecX q(model.nv), v(model.nv), tau(model.nv);
  for (int i = 0; i < model.nv; ++i) {
    q[i] = 0.3 * (i + 1);
    v[i] = -0.2 * i;
    tau[i] = 1.5 - i;
  }
  const colloco::VecX qdd = colloco::aba(model, data, q, v, tau);
  const colloco::VecX back = colloco::rnea(model, data, q, v, qdd);
  const double err = (back - tau).cwiseAbs().maxCoeff();
  // ABA then RNEA is the identity up to rounding: 1e-9 is far above it for a two-link leg
  if (!(err < 1e-9)) {
    std::fprintf(stderr, "consumer: RNEA(ABA(tau)) - tau = %g\n", err);
    return 1;
  }
  const auto scenario = colloco::scenario::loadScenario(share + "/scenarios/kick.yaml");
  const auto mjModel = colloco::mj::loadXmlString(colloco::mj::exportMjcf(model));
  std::printf(
      "consumer: %s nv=%d, qdd[0]=%.17g, |RNEA(ABA(tau)) - tau| = %g; scenario %s with "
      "%zu phase(s); MuJoCo model with %d dofs\n",
      model.name.c_str(), model.nv, qdd[0], err, scenario.name.c_str(), scenario.phases.size(),
      mjModel->nv);
  return mjModel->nv == model.nv && scenario.nv() == model.nv ? 0 : 1;
}
