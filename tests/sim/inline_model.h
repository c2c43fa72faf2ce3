#pragma once
// Test helper: MuJoCo models from inline MJCF text (through MuJoCo's virtual file system).

#include <mujoco/mujoco.h>

#include <memory>
#include <stdexcept>
#include <string>

namespace declutter::sim::testing {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

/// Compiles MJCF text; throws std::runtime_error with MuJoCo's message on failure.
inline ModelPtr LoadInlineModel(const std::string& xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* kName = "inline_model.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0) throw std::runtime_error("VFS full");
  const int index = mj_findFileVFS(vfs.get(), kName);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[index]));
  char error[1000] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof(error));
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MJCF: ") + error);
  return ModelPtr(m);
}

/// Data for `m` with mj_forward already run (camera and geom poses up to date).
inline DataPtr MakeData(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  mj_forward(m, d.get());
  return d;
}

}  // namespace declutter::sim::testing
