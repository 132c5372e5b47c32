#include "cli/run_output_dir.h"

#include <unistd.h>

#include <filesystem>

namespace rotpatch::cli {

namespace fs = std::filesystem;

namespace {

std::string withoutTrailingSlash(std::string d) {
  while (d.size() > 1 && d.back() == '/') d.pop_back();
  return d;
}

// A name beside `dir` that does not exist yet.
std::string freshSibling(const std::string& dir, const std::string& tag) {
  for (int n = 0;; ++n) {
    const std::string p = dir + "." + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(n);
    std::error_code ec;
    if (!fs::exists(p, ec)) return p;
  }
}

}  // namespace

StagedDirectory::StagedDirectory(std::string dir, std::vector<std::string> markers)
    : dir_(withoutTrailingSlash(std::move(dir))), markers_(std::move(markers)) {}

StagedDirectory::~StagedDirectory() {
  if (!committed_ && !staging_.empty()) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

Status StagedDirectory::open() {
  std::error_code ec;
  if (dir_.empty()) return Status::invalidInput("--out: the output directory is empty");
  if (fs::exists(dir_, ec)) {
    if (!fs::is_directory(dir_, ec)) return Status::invalidInput(dir_ + ": exists and is not a directory");
    const bool empty = fs::is_empty(dir_, ec);
    bool previousRun = false;
    std::string names;
    for (const auto& m : markers_) {
      previousRun = previousRun || fs::exists(fs::path(dir_) / m, ec);
      names += (names.empty() ? "" : m == markers_.back() ? " or " : ", ") + m;
    }
    if (!empty && !previousRun)
      return Status::invalidInput(dir_ + ": exists and is not a rotpatch output directory (no " +
                                  names + "); choose another --out");
  }
  const fs::path parent = fs::path(dir_).parent_path();
  if (!parent.empty()) {
    fs::create_directories(parent, ec);
    if (ec) return Status::io(parent.string() + ": cannot create the directory");
  }
  staging_ = freshSibling(dir_, "tmp");
  fs::create_directory(staging_, ec);
  if (ec) {
    staging_.clear();
    return Status::io(dir_ + ": cannot create a directory beside it");
  }
  cleanup_.reset(staging_);
  return Status::ok();
}

Status StagedDirectory::commit() {
  std::error_code ec;
  std::string old;
  if (fs::exists(dir_, ec)) {
    old = freshSibling(dir_, "old");
    fs::rename(dir_, old, ec);
    if (ec) return Status::io(dir_ + ": cannot move the previous output aside (" + ec.message() + ")");
  }
  fs::rename(staging_, dir_, ec);
  if (ec) {
    std::error_code ec2;
    if (!old.empty()) fs::rename(old, dir_, ec2);
    return Status::io(dir_ + ": cannot move the new output into place (" + ec.message() + ")");
  }
  committed_ = true;
  cleanup_.reset();
  if (!old.empty()) fs::remove_all(old, ec);
  return Status::ok();
}

}  // namespace rotpatch::cli
