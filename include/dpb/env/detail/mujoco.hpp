#pragma once
/// \file
/// MuJoCo resources as RAII owners: the model and data (`dpb::env::mj_model_ptr`,
/// `mj_data_ptr`), a heap-allocated virtual file system, and the lock around MuJoCo's
/// process-wide model loading. Used by the Tosser environment.

#include <mujoco/mujoco.h>

#include <algorithm>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>

namespace dpb::env {

/// Deletes an mjModel with mj_deleteModel.
struct mj_model_deleter {
  void operator()(mjModel* m) const noexcept { mj_deleteModel(m); }
};

/// Deletes an mjData with mj_deleteData.
struct mj_data_deleter {
  void operator()(mjData* d) const noexcept { mj_deleteData(d); }
};

/// Owns an mjModel.
using mj_model_ptr = std::unique_ptr<mjModel, mj_model_deleter>;

/// Owns an mjData.
using mj_data_ptr = std::unique_ptr<mjData, mj_data_deleter>;

namespace detail {

/// mj_loadXML keeps process-wide state (the last model parsed, and the error handlers it installs
/// while compiling), so dpb serialises its own loads.
inline std::mutex& mujoco_load_mutex() {
  static std::mutex m;
  return m;
}

/// A heap-allocated mjVFS (the struct is about 2 MB) that frees its files on destruction.
class mj_vfs {
 public:
  mj_vfs() : vfs_(std::make_unique<mjVFS>()) { mj_defaultVFS(vfs_.get()); }
  mj_vfs(const mj_vfs&) = delete;
  mj_vfs& operator=(const mj_vfs&) = delete;
  ~mj_vfs() { mj_deleteVFS(vfs_.get()); }
  const mjVFS* get() const noexcept { return vfs_.get(); }

  /// Adds a file `name` holding `content`; returns false when MuJoCo refuses it.
  bool add(const char* name, std::string_view content) {
    if (mj_makeEmptyFileVFS(vfs_.get(), name, static_cast<int>(content.size())) != 0) return false;
    const int i = mj_findFileVFS(vfs_.get(), name);
    if (i < 0) return false;
    std::copy(content.begin(), content.end(), static_cast<char*>(vfs_->filedata[i]));
    return true;
  }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

}  // namespace detail

}  // namespace dpb::env
