#include "cli/progress_reporter.h"

#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <sstream>

#include "cli/cli_common.h"
#include "geometry/core/abort_cleanup.h"

namespace rotpatch::cli {

namespace {

// The first SIGINT or SIGTERM (its number; 0 before).
volatile std::sig_atomic_t gSignal = 0;
// Child processes to pass a second signal on to (registerChildProcess); 0 for a free slot.
constexpr int kChildSlots = 256;
std::atomic<pid_t> gChildren[kChildSlots];

extern "C" void onInterrupt(int sig) {
  const int savedErrno = errno;
  if (gSignal) {
    // Second signal: abort at once. The registered staging paths are removed and the registered
    // children get the signal too (async-signal-safe calls only), then the default action.
    for (auto& c : gChildren)
      if (const pid_t pid = c.load(); pid > 0) ::kill(pid, sig);
    removeAbortCleanupPaths();
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    errno = savedErrno;
    return;
  }
  gSignal = sig;
  recordInterruptSignal(sig);
  static const char intMsg[] =
      "\nrotpatch: interrupted; stopping after the current step (Ctrl-C again to abort at once)\n";
  static const char termMsg[] =
      "\nrotpatch: terminated; stopping after the current step (a second SIGTERM aborts at once)\n";
  const char* msg = sig == SIGTERM ? termMsg : intMsg;
  const size_t len = sig == SIGTERM ? sizeof termMsg - 1 : sizeof intMsg - 1;
  ssize_t ignored = ::write(STDERR_FILENO, msg, len);
  (void)ignored;
  errno = savedErrno;
}

std::string seconds(double s) {
  std::ostringstream o;
  o.setf(std::ios::fixed);
  o.precision(s < 10 ? 2 : 1);
  o << s << " s";
  return o.str();
}

}  // namespace

void installInterruptHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    struct sigaction sa = {};
    sa.sa_handler = onInterrupt;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);
    sigaddset(&sa.sa_mask, SIGTERM);
    sa.sa_flags = SA_RESTART;
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
  });
}

bool interruptRequested() { return gSignal != 0; }

int interruptSignal() { return gSignal; }

void registerChildProcess(pid_t pid) {
  for (auto& c : gChildren) {
    pid_t expected = 0;
    if (c.compare_exchange_strong(expected, pid)) return;
  }
}

void unregisterChildProcess(pid_t pid) {
  for (auto& c : gChildren) {
    pid_t expected = pid;
    if (c.compare_exchange_strong(expected, 0)) return;
  }
}

StderrProgress::StderrProgress(bool quiet) : StderrProgress(quiet, ::isatty(STDERR_FILENO) == 1) {}

StderrProgress::StderrProgress(bool quiet, bool terminal)
    : quiet_(quiet), terminal_(terminal), start_(Clock::now()) {}

StderrProgress::~StderrProgress() { finish(); }

bool StderrProgress::cancelled() const { return interruptRequested(); }

void StderrProgress::endStage(Clock::time_point now) {
  if (stage_.empty()) return;
  const double st = std::chrono::duration<double>(now - stageStart_).count();
  const double total = std::chrono::duration<double>(now - start_).count();
  if (terminal_) {
    std::cerr << "\r\033[K"
              << "rotpatch: " << stage_ << " done in " << seconds(st) << " (" << seconds(total)
              << " in all)" << std::endl;
  } else {
    std::cerr << "rotpatch: " << stage_ << " done in " << seconds(st) << " (" << seconds(total)
              << " in all)" << std::endl;
  }
  lineOpen_ = false;
  stage_.clear();
}

void StderrProgress::report(const std::string& stage, double fraction) {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto now = Clock::now();
  fraction = std::min(1.0, std::max(0.0, fraction));
  if (stage != stage_) {
    endStage(now);
    stage_ = stage;
    stageStart_ = now;
    lastFraction_ = -1.0;
    lastDraw_ = Clock::time_point{};
  }
  const double st = std::chrono::duration<double>(now - stageStart_).count();
  if (terminal_) {
    // Redraw at most ten times a second, and always at 0 and 1.
    if (fraction < 1.0 && fraction > 0.0 && now - lastDraw_ < std::chrono::milliseconds(100))
      return;
    lastDraw_ = now;
    const int width = 30;
    const int filled = static_cast<int>(fraction * width + 0.5);
    std::cerr << "\r\033[K"
              << "rotpatch: " << stage << " [" << std::string(filled, '#')
              << std::string(width - filled, '.') << "] " << static_cast<int>(fraction * 100)
              << "% " << seconds(st) << std::flush;
    lineOpen_ = true;
    if (fraction >= 1.0) endStage(now);
  } else {
    // Plain lines: every further 25% and the end as the "done" line.
    if (fraction >= 1.0) {
      endStage(now);
      return;
    }
    // The start is silent, so that a command that fails at once prints one line only.
    if (lastFraction_ < 0) {
      lastFraction_ = fraction;
      return;
    }
    if (fraction < lastFraction_ + 0.25) return;
    lastFraction_ = fraction;
    std::cerr << "rotpatch: " << stage << " " << static_cast<int>(fraction * 100) << "% "
              << seconds(st) << std::endl;
  }
}

void StderrProgress::finish() {
  if (quiet_) return;
  std::lock_guard<std::mutex> lock(mutex_);
  // An unfinished bar is erased (the "done" lines of finished stages stay).
  if (lineOpen_ && terminal_) std::cerr << "\r\033[K" << std::flush;
  lineOpen_ = false;
  stage_.clear();
}

}  // namespace rotpatch::cli
