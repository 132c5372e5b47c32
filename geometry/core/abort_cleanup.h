#pragma once
// Paths to remove when the process is aborted at once (a second Ctrl-C or SIGTERM, see
// cli/progress_reporter.h): the staging directories and temporary files that would otherwise be
// left half-written. The paths are registered beforehand in fixed slots, so that the signal
// handler removes them with async-signal-safe calls only (_Fork, execve of /bin/rm -rf, waitpid).

#include <string>

namespace rotpatch {

/// Registers `path` (a file or a directory, removed with everything in it) for removal on abort.
/// Returns the slot for unregisterAbortCleanup, or -1 when every slot is taken or the path is too
/// long (nothing is then removed on abort). Thread-safe.
int registerAbortCleanup(const std::string& path);

/// Forgets a slot of registerAbortCleanup (-1: nothing). Thread-safe.
void unregisterAbortCleanup(int slot);

/// Removes every registered path. Async-signal-safe; for the abort path of a signal handler.
void removeAbortCleanupPaths() noexcept;

/// Registers a path for its lifetime (see registerAbortCleanup).
class AbortCleanup {
 public:
  AbortCleanup() = default;
  explicit AbortCleanup(const std::string& path) : slot_(registerAbortCleanup(path)) {}
  ~AbortCleanup() { unregisterAbortCleanup(slot_); }
  AbortCleanup(const AbortCleanup&) = delete;
  AbortCleanup& operator=(const AbortCleanup&) = delete;
  /// Registers `path` instead of the current one ("" only forgets it).
  void reset(const std::string& path = "") {
    unregisterAbortCleanup(slot_);
    slot_ = path.empty() ? -1 : registerAbortCleanup(path);
  }

 private:
  int slot_ = -1;
};

}  // namespace rotpatch
