#pragma once
// Shared pieces of the subcommands: exit codes, messages, warnings and the global flags.

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "geometry/core/status.h"

namespace rotpatch::cli {

/// Exit codes, the same for every command (docs/user_guide.md, "Command-line conventions"):
/// 0 done; 1 done but short of a stated target (eps_s, a tolerance, a verification), or the
/// method itself failed (a solver, a STEP shape); 2 bad input or options; 130 interrupted
/// (SIGINT, Ctrl-C); 143 terminated (SIGTERM).
enum ExitCode {
  kExitOk = 0,
  kExitFailure = 1,
  kExitBadInput = 2,
  kExitInterrupted = 130,
  kExitTerminated = 143
};

/// The exit code of an interrupted command: 143 (128 + 15) once SIGTERM arrived, 130 otherwise.
int interruptExitCode();

/// Records the first signal (SIGINT or SIGTERM) for interruptExitCode; async-signal-safe (called
/// by the handler of cli/progress_reporter.h).
void recordInterruptSignal(int signal) noexcept;

/// Prints "rotpatch: <message>" on stderr (pending warnings first, staging paths removed) and
/// returns the exit code for the status.
int reportFailure(const Status& status);

/// A warning. Printed at once with --verbose; otherwise collected and printed by
/// flushWarnings(), where warnings that differ only in their numbers and names are summarised
/// in one line: the count and the first five. Nothing with --quiet.
void warn(const std::string& line);

/// Prints the pending warnings (see warn); called before a command's summary and at exit.
void flushWarnings();

/// The warning lines flushWarnings() prints for `warnings` (without the "rotpatch: warning: "
/// prefix): alike warnings (the same text once digits are ignored) in one line.
std::vector<std::string> summariseWarnings(const std::vector<std::string>& warnings);

/// `text` with the staging names of the output directories removed: "DIR.tmp-123-0/x" ->
/// "DIR/x", "fab/.export-123/x" -> "fab/x", "f.json.tmp.123.4" -> "f.json".
std::string withoutStagingPaths(std::string text);

/// Levenshtein distance of two strings.
int editDistance(const std::string& a, const std::string& b);

/// The candidate closest to `word` by edit distance, if close enough to be a typo (at most a
/// third of the word's length, at least 1; or `word` is a prefix of it); "" otherwise.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

/// " (did you mean X?)" for closestMatch, or "".
std::string didYouMean(const std::string& word, const std::vector<std::string>& candidates);

/// Global flags, accepted anywhere on the line (before or after the command).
struct GlobalOptions {
  bool quiet = false;    ///< -q: no progress or warnings
  bool verbose = false;  ///< -v: every warning as it comes, none summarised
  int threads = -1;      ///< --threads N: -1 when not given (each command's default)
};
GlobalOptions& globalOptions();

}  // namespace rotpatch::cli
