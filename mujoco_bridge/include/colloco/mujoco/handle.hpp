// RAII ownership of MuJoCo models and data, and MuJoCo's errors as C++ exceptions.
#pragma once

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace colloco::mj {

/// A MuJoCo error (mju_error) or a model that fails to compile.
class MujocoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Installs handlers so that mju_error throws MujocoError and mju_warning is logged to stderr
/// (MuJoCo's defaults wait for Enter and exit). Idempotent; called by every loader below.
void installErrorHandlers();

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Compiles an MJCF or URDF document given as a string (MuJoCo's XML loader through a virtual
/// file). `name` is used in messages and as the virtual file name (its extension matters little).
ModelPtr loadXmlString(const std::string& xml, const std::string& name = "model.xml");
/// Compiles an MJCF or URDF file.
ModelPtr loadXmlFile(const std::string& path);
/// mjData for a model.
DataPtr makeData(const mjModel* m);

}  // namespace colloco::mj
