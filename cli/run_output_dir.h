#pragma once
// An output directory filled as a whole or not at all: the files are written into a staging
// directory beside it (DIR.tmp-<pid>-<n>), which replaces DIR by renames only when every file
// is written. A run that fails or is interrupted removes its staging directory; DIR is then as
// it was. A previous run's DIR is replaced; a directory that holds anything else is refused.
// The staging directory is registered for removal on an abort (geometry/core/abort_cleanup.h).

#include <string>
#include <vector>

#include "geometry/core/abort_cleanup.h"

#include "geometry/core/status.h"

namespace rotpatch::cli {

/// A staging directory for `dir` (created by open, moved into place by commit, removed by the
/// destructor unless committed).
class StagedDirectory {
 public:
  /// `markers`: the files of which one marks `dir` as a previous output that may be replaced.
  explicit StagedDirectory(std::string dir,
                           std::vector<std::string> markers = {"config.json", "report.json"});
  ~StagedDirectory();
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;

  /// Checks that `dir` is absent, empty or a previous rotpatch output (it has one of the
  /// markers), then creates the staging directory. Errors name `dir`.
  Status open();
  /// The staging directory (valid after open).
  const std::string& path() const { return staging_; }
  /// Replaces `dir` by the staging directory (renames: a previous `dir` is moved aside first and
  /// removed after). Errors name `dir`; the previous `dir` is restored if the swap fails.
  Status commit();

 private:
  std::string dir_;
  std::vector<std::string> markers_;
  std::string staging_;
  AbortCleanup cleanup_;
  bool committed_ = false;
};

}  // namespace rotpatch::cli
