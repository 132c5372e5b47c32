#pragma once
// Progress on stderr and Ctrl-C: a bar redrawn in place when stderr is a terminal, plain lines
// otherwise (logs, CI), nothing with --quiet; SIGINT or SIGTERM sets the cancel flag so that the
// running stage returns Status::interrupted and the command exits 130 (SIGINT) or 143 (SIGTERM)
// without writing.

#include <sys/types.h>

#include <chrono>
#include <mutex>
#include <string>

#include "geometry/core/progress.h"

namespace rotpatch::cli {

/// The Progress of the CLI: the stage, its progress and the elapsed time on stderr; cancelled
/// once SIGINT or SIGTERM arrived (see installInterruptHandler).
class StderrProgress : public Progress {
 public:
  /// `quiet`: report nothing (cancellation still works). `terminal`: draw a bar in place
  /// (default: whether stderr is a terminal).
  explicit StderrProgress(bool quiet);
  StderrProgress(bool quiet, bool terminal);
  ~StderrProgress() override;

  void report(const std::string& stage, double fraction) override;
  bool cancelled() const override;
  /// Erases an unfinished bar before other output (finished stages keep their "done" line).
  void finish();

 private:
  using Clock = std::chrono::steady_clock;
  void endStage(Clock::time_point now);
  mutable std::mutex mutex_;
  bool quiet_;
  bool terminal_;
  std::string stage_;
  double lastFraction_ = -1.0;
  Clock::time_point start_, stageStart_, lastDraw_;
  bool lineOpen_ = false;
};

/// Installs the handler of SIGINT and SIGTERM (once; every command that writes calls it). The
/// first signal sets the cancel flag seen by every StderrProgress (and interruptRequested); the
/// command stops at its next check and exits interruptExitCode() (cli_common.h: 130, or 143 after
/// SIGTERM) with its outputs as they were.
/// A second signal aborts at once: the paths registered with registerAbortCleanup
/// (geometry/core/abort_cleanup.h: staging directories, temporary files) are removed, the
/// registered child processes get the same signal, and the signal's default action ends the
/// process (the shell sees 130 or 143). Only async-signal-safe calls are made in the handler.
void installInterruptHandler();

/// True once SIGINT or SIGTERM arrived.
bool interruptRequested();

/// The first signal that arrived (SIGINT or SIGTERM), 0 before.
int interruptSignal();

/// A child process that a second signal is passed on to (sweep's runs), until unregistered.
void registerChildProcess(pid_t pid);
void unregisterChildProcess(pid_t pid);

}  // namespace rotpatch::cli
