#include "geometry/core/atomic_file.h"

#include <unistd.h>

#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "geometry/core/abort_cleanup.h"

namespace rotpatch {

Status writeFileAtomically(const std::string& path, const std::function<bool(std::ostream&)>& write,
                           bool binary) {
  static std::atomic<int> counter{0};
  const std::string tmp =
      path + ".tmp." + std::to_string(::getpid()) + "." + std::to_string(counter.fetch_add(1));
  const AbortCleanup cleanup(tmp);  // removed if the process is aborted while writing it
  bool ok = false;
  std::string why = "cannot be written";
  try {
    std::ofstream out(tmp, binary ? std::ios::binary | std::ios::out : std::ios::out);
    if (out) {
      out.precision(17);
      ok = write(out);
      out.flush();
      ok = ok && static_cast<bool>(out);
      out.close();
      ok = ok && !out.fail();
    }
  } catch (const std::exception& e) {
    ok = false;
    why = std::string("cannot be written: ") + e.what();
  }
  if (ok && std::rename(tmp.c_str(), path.c_str()) == 0) return Status::ok();
  std::remove(tmp.c_str());
  return Status::io(path + ": " + why);
}

Status makeDirectories(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Status::io(dir + ": cannot create directory (" + ec.message() + ")");
  return Status::ok();
}

}  // namespace rotpatch
