#include "geometry/core/abort_cleanup.h"

#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstring>

namespace rotpatch {

namespace {

constexpr int kSlots = 32;
constexpr size_t kMaxPath = 4096;
// A slot: 0 free, 1 being filled, 2 registered (the handler removes only these).
std::atomic<int> gState[kSlots];
char gPath[kSlots][kMaxPath];

}  // namespace

int registerAbortCleanup(const std::string& path) {
  if (path.empty() || path.size() >= kMaxPath) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (!gState[i].compare_exchange_strong(expected, 1)) continue;
    std::memcpy(gPath[i], path.c_str(), path.size() + 1);
    gState[i].store(2);
    return i;
  }
  return -1;
}

void unregisterAbortCleanup(int slot) {
  if (slot >= 0 && slot < kSlots) gState[slot].store(0);
}

void removeAbortCleanupPaths() noexcept {
  static char rm[] = "/bin/rm", rf[] = "-rf", dashes[] = "--";
  for (int i = 0; i < kSlots; ++i) {
    if (gState[i].load() != 2) continue;
    char* argv[] = {rm, rf, dashes, gPath[i], nullptr};
    char* envp[] = {nullptr};
    // _Fork: fork without the atfork handlers, async-signal-safe (POSIX.1-2024, glibc 2.34).
    const pid_t pid = ::_Fork();
    if (pid == 0) {
      ::execve(rm, argv, envp);
      ::_exit(127);
    }
    if (pid < 0) continue;
    int status;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
  }
}

}  // namespace rotpatch
