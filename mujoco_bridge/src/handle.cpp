#include "colloco/mujoco/handle.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <mutex>

namespace colloco::mj {

namespace {
void throwingError(const char* msg) {
  throw MujocoError(std::string("MuJoCo: ") + msg);
}
void loggingWarning(const char* msg) {
  std::fprintf(stderr, "MuJoCo warning: %s\n", msg);
}
std::mutex& loaderMutex() {
  static std::mutex mutex;
  return mutex;
}
}  // namespace

void installErrorHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = throwingError;
    mju_user_warning = loggingWarning;
  });
}

ModelPtr loadXmlString(const std::string& xml, const std::string& name) {
  installErrorHandlers();
  // MuJoCo 2.2 loads from files (or a VFS); a VFS keeps this free of temporary files.
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string file = std::filesystem::path(name).filename().string();
  if (mj_makeEmptyFileVFS(&vfs, file.c_str(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw MujocoError(name + ": cannot create MuJoCo virtual file");
  }
  const int index = mj_findFileVFS(&vfs, file.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[index]));
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    // MuJoCo 2.2's loader keeps the last model it parsed in a global (for mj_saveLastXML):
    // parallel loads (robustness sweeps, Python threads) take turns
    const std::lock_guard<std::mutex> lock(loaderMutex());
    m = mj_loadXML(file.c_str(), &vfs, error, sizeof(error));
  }
  mj_deleteVFS(&vfs);
  if (!m) throw MujocoError(name + ": MuJoCo could not compile the model: " + error);
  return ModelPtr(m);
}

ModelPtr loadXmlFile(const std::string& path) {
  installErrorHandlers();
  char error[1024] = "";
  mjModel* m = nullptr;
  {
    const std::lock_guard<std::mutex> lock(loaderMutex());
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  }
  if (!m) throw MujocoError(path + ": MuJoCo could not compile the model: " + error);
  return ModelPtr(m);
}

DataPtr makeData(const mjModel* m) {
  installErrorHandlers();
  mjData* d = mj_makeData(m);
  if (!d) throw MujocoError("MuJoCo could not allocate mjData");
  return DataPtr(d);
}

}  // namespace colloco::mj
