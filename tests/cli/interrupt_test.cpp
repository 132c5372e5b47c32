// Ctrl-C and SIGTERM: a real SIGINT (SIGTERM) sent to a running `rotpatch run`, `fabricate`,
// `export` or `report` in the middle of its longest stage stops it with exit code 130 (143), one
// line saying so, and no half-written output: the output directory is absent (or, if it held a
// previous output, unchanged) and no staging directory or temporary file is left. A second
// signal aborts at once and still removes the staging directory.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <gtest/gtest.h>
#include <map>
#include <thread>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::TempDir;

namespace fs = std::filesystem;

// Starts `rotpatch ARGS...` with stderr into errFile and stdout to /dev/null; returns its pid.
pid_t startCommand(const std::vector<std::string>& args, const std::string& errFile) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    const std::string cli = testing::cliPath();
    std::vector<char*> argv = {const_cast<char*>(cli.c_str())};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli.c_str(), argv.data());
    ::_exit(127);
  }
  return pid;
}

// Starts `rotpatch run MESH --out OUT` with stderr into errFile; returns its pid.
pid_t startRun(const std::string& mesh, const std::string& out, const std::string& errFile) {
  return startCommand({"run", mesh, "--out", out}, errFile);
}

// Waits until `found()` (true) or the process ended or 120 s passed (false).
template <class F>
bool waitFor(F found, pid_t pid) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (found()) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

// Whether some entry of `dir` (recursively, if it exists) has a name containing `part`.
bool hasEntry(const fs::path& dir, const std::string& part) {
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->path().filename().string().find(part) != std::string::npos) return true;
  return false;
}

// Whether process `pid` has `file` open (/proc/PID/fd).
bool hasOpen(pid_t pid, const std::string& file) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc/" + std::to_string(pid) + "/fd", ec)) {
    std::error_code ec2;
    if (fs::read_symlink(e.path(), ec2).filename() == file) return true;
  }
  return false;
}

// Every file under `dir`, relative path -> contents (directories as "<dir>").
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> out;
  for (const auto& e : fs::recursive_directory_iterator(dir)) {
    const std::string rel = fs::relative(e.path(), dir).string();
    out[rel] = e.is_directory() ? "<dir>" : testing::readText(e.path().string());
  }
  return out;
}

// An n x n quad grid on a doubly curved surface (metres), every face its own shape.
void writeQuadGrid(const std::string& path, int n) {
  std::ofstream o(path);
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) {
      const double x = 0.5 * i, y = 0.5 * j;
      o << "v " << x << " " << y << " " << 0.02 * (x * x + 0.7 * y * y) + 0.05 * std::sin(1.3 * x * y)
        << "\n";
    }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const int a = i * (n + 1) + j + 1, b = a + n + 1;
      o << "f " << a << " " << b << " " << b + 1 << " " << a + 1 << "\n";
    }
}

// Waits until `text` appears in the file (true) or the process ended or 120 s passed (false).
bool waitForText(const std::string& file, const std::string& text, pid_t pid) {
  return waitFor([&] { return testing::readText(file).find(text) != std::string::npos; }, pid);
}

int waitExit(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

class Interrupt : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = dir_.file("roof.obj");
    auto r = testing::runCommand("'" + testing::cliPath() + "' example roof --triangles 20000 --out '" + mesh_ + "'");
    ASSERT_EQ(r.exitCode, 0) << r.err;
  }
  // Sends `sig` once the run has loaded its input and entered the method's stages.
  int interruptRun(const std::string& out, std::string& err, int sig = SIGINT) {
    const std::string errFile = dir_.file("err.txt");
    const pid_t pid = startRun(mesh_, out, errFile);
    EXPECT_TRUE(waitForText(errFile, "load done", pid)) << testing::readText(errFile);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, sig);
    const int code = waitExit(pid);
    err = testing::readText(errFile);
    return code;
  }
  TempDir dir_;
  std::string mesh_;
};

TEST_F(Interrupt, SigintStopsTheRunWithExit130AndNothingIsWritten) {
  std::string err;
  const int code = interruptRun(dir_.file("out"), err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"err.txt", "roof.obj"}));
}

TEST_F(Interrupt, APreviousRunInTheOutputDirectoryStaysAsItWas) {
  std::filesystem::create_directories(dir_.path() / "out");
  testing::writeText(dir_.file("out/report.json"), "{\"previous\": true}\n");
  testing::writeText(dir_.file("out/quadmesh.obj"), "# previous\n");
  std::string err;
  const int code = interruptRun(dir_.file("out"), err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_EQ(testing::readText(dir_.file("out/report.json")), "{\"previous\": true}\n");
  EXPECT_EQ(testing::readText(dir_.file("out/quadmesh.obj")), "# previous\n");
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"err.txt", "out", "roof.obj"}));
}

TEST_F(Interrupt, SigtermStopsTheRunWithExit143AndNothingIsWritten) {
  std::string err;
  const int code = interruptRun(dir_.file("out"), err, SIGTERM);
  EXPECT_EQ(code, 143) << err;
  EXPECT_NE(err.find("terminated"), std::string::npos) << err;
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"err.txt", "roof.obj"}));
}

// fabricate, export and report on inputs large enough for their longest stage to take a while.
class InterruptCommand : public ::testing::Test {
 protected:
  // Runs `rotpatch ARGS`, sends `sig` once `ready()` (and `delayMs` more); returns the exit code
  // (128 + the signal if it ended the process) and the stderr in `err`.
  template <class F>
  int interrupt(const std::vector<std::string>& args, F ready, int sig, std::string& err,
                int delayMs = 0, bool twice = false) {
    const std::string errFile = dir_.file("err.txt");
    const pid_t pid = startCommand(args, errFile);
    EXPECT_TRUE(waitFor(ready, pid)) << testing::readText(errFile);
    std::this_thread::sleep_for(std::chrono::milliseconds(delayMs));
    ::kill(pid, sig);
    if (twice) {  // once the first one is handled (its line on stderr)
      EXPECT_TRUE(waitForText(errFile, "stopping after the current step", pid));
      ::kill(pid, sig);
    }
    const auto lastSignal = std::chrono::steady_clock::now();
    int status = 0;
    ::waitpid(pid, &status, 0);
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    endedBySignal_ = WIFSIGNALED(status);
    secondsToExit_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - lastSignal).count();
    err = testing::readText(errFile);
    fs::remove(errFile);
    return code;
  }
  // A FABDIR of `rotpatch fabricate` from an n x n grid.
  std::string fabricated(const std::string& name, int n) {
    const std::string grid = dir_.file(name + ".obj");
    writeQuadGrid(grid, n);
    const std::string fab = dir_.file(name);
    auto r = testing::runCommand("'" + testing::cliPath() + "' -q fabricate '" + grid + "' --out '" +
                                 fab + "' --units m");
    EXPECT_EQ(r.exitCode, 0) << r.err;
    fs::remove(grid);
    return fab;
  }
  TempDir dir_;
  double secondsToExit_ = 0;  ///< from the last signal sent to the end of the process
  bool endedBySignal_ = false;  ///< ended by the signal's default action (not an exit code)
};

// The longest stage of fabricate is the fabrication itself (between reading the input and
// writing FABDIR): the signal is sent once the staging directory beside FABDIR exists.
TEST_F(InterruptCommand, FabricateSigintLeavesAPreviousFabdirAsItWas) {
  const std::string fab = fabricated("fab", 3);
  const auto before = snapshot(fab);
  writeQuadGrid(dir_.file("grid.obj"), 40);
  std::string err;
  const int code = interrupt({"fabricate", dir_.file("grid.obj"), "--out", fab, "--units", "m"},
                             [&] { return hasEntry(dir_.path(), "fab.tmp-"); }, SIGINT, err, 200);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_EQ(snapshot(fab), before);
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"fab", "grid.obj"}));
}

TEST_F(InterruptCommand, FabricateSigtermIntoANewFabdirWritesNothing) {
  writeQuadGrid(dir_.file("grid.obj"), 40);
  std::string err;
  const int code = interrupt({"fabricate", dir_.file("grid.obj"), "--out", dir_.file("fab"), "--units", "m"},
                             [&] { return hasEntry(dir_.path(), "fab.tmp-"); }, SIGTERM, err, 200);
  EXPECT_EQ(code, 143) << err;
  EXPECT_NE(err.find("terminated"), std::string::npos) << err;
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"grid.obj"}));
}

// A second signal aborts at once (the process ends by the signal) and the registered staging
// directory is removed all the same.
TEST_F(InterruptCommand, ASecondSignalAbortsAtOnceAndRemovesTheStagingDirectory) {
  writeQuadGrid(dir_.file("grid.obj"), 40);
  std::string err;
  int code = 0;
  // The second signal follows the first by the few milliseconds of seeing its line on stderr;
  // should the fabrication reach its next check in between and stop by itself (a race of the
  // test, not of the handler), the attempt is repeated, at most three times.
  for (int attempt = 0; attempt < 3; ++attempt) {
    code = interrupt({"fabricate", dir_.file("grid.obj"), "--out", dir_.file("fab"), "--units", "m"},
                     [&] { return hasEntry(dir_.path(), "fab.tmp-"); }, SIGINT, err, 100, true);
    if (endedBySignal_) break;
  }
  EXPECT_TRUE(endedBySignal_) << "aborted, not stopped at a check: " << err;
  EXPECT_EQ(code, 130) << err;  // 128 + SIGINT
  EXPECT_NE(err.find("interrupted; stopping"), std::string::npos) << err;
  EXPECT_LT(secondsToExit_, 0.5);  // at once, not at the next check
  EXPECT_EQ(dir_.entries(), (std::vector<std::string>{"grid.obj"}));
}

// export: SIGINT in the middle of the STEP stage (once the first class's file is in the staging
// directory FABDIR/.export-<pid>/step/).
TEST_F(InterruptCommand, ExportSigintDuringStepLeavesFabdirAsItWas) {
  const std::string fab = fabricated("fab", 6);
  const auto before = snapshot(fab);
  std::string err;
  const int code = interrupt({"export", fab},
                             [&] { return hasEntry(fs::path(fab), ".step") && hasEntry(fs::path(fab), ".export-"); },
                             SIGINT, err);
  EXPECT_EQ(code, 130) << err;
  EXPECT_NE(err.find("interrupted"), std::string::npos) << err;
  EXPECT_EQ(snapshot(fab), before);
}

// export: SIGTERM in the DXF stage (the nesting; once assembly.step is staged), over a previous
// export's files.
TEST_F(InterruptCommand, ExportSigtermDuringDxfLeavesAPreviousExportAsItWas) {
  const std::string fab = fabricated("fab", 6);
  auto r = testing::runCommand("'" + testing::cliPath() + "' -q export '" + fab + "' --dxf");
  ASSERT_EQ(r.exitCode, 0) << r.err;
  const auto before = snapshot(fab);
  std::string err;
  const int code = interrupt({"export", fab},
                             [&] { return hasEntry(fs::path(fab), "assembly.step"); }, SIGTERM, err);
  EXPECT_EQ(code, 143) << err;
  EXPECT_NE(err.find("terminated"), std::string::npos) << err;
  EXPECT_EQ(snapshot(fab), before);
}

// report: SIGTERM while it reads the mesh of a large run directory (its longest stage).
TEST_F(InterruptCommand, ReportSigtermWritesNoReport) {
  const fs::path run = dir_.path() / "run";
  fs::create_directories(run);
  testing::writeText((run / "report.json").string(), "{}\n");
  writeQuadGrid((run / "quadmesh.obj").string(), 300);
  const auto before = snapshot(run);
  std::string err;
  const std::string errFile = dir_.file("err.txt");
  const pid_t pid = startCommand({"report", run.string()}, errFile);
  EXPECT_TRUE(waitFor([&] { return hasOpen(pid, "quadmesh.obj"); }, pid)) << testing::readText(errFile);
  ::kill(pid, SIGTERM);
  const int code = waitExit(pid);
  err = testing::readText(errFile);
  EXPECT_EQ(code, 143) << err;
  EXPECT_NE(err.find("terminated"), std::string::npos) << err;
  EXPECT_EQ(snapshot(run), before);
}

// The children of `pid` (/proc/*/stat).
std::vector<pid_t> childrenOf(pid_t pid) {
  std::vector<pid_t> out;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    const std::string stat = testing::readText((e.path() / "stat").string());
    const size_t close = stat.rfind(')');
    if (close == std::string::npos) continue;
    char state;
    int ppid;
    if (std::sscanf(stat.c_str() + close + 1, " %c %d", &state, &ppid) == 2 && ppid == pid)
      out.push_back(std::stoi(name));
  }
  return out;
}

// Whether process `pid` is gone (or a zombie: ended, not yet reaped).
bool ended(pid_t pid) {
  const std::string stat = testing::readText("/proc/" + std::to_string(pid) + "/stat");
  const size_t close = stat.rfind(')');
  return close == std::string::npos || stat.compare(close, 4, ") Z ") == 0;
}

// sweep: SIGTERM stops it and is passed on to its runs; a second SIGTERM aborts the sweep at once
// and its runs with it (each removing its staging directory).
TEST_F(Interrupt, ASecondSigtermEndsTheSweepAndItsRuns) {
  const std::string errFile = dir_.file("err.txt");
  const pid_t pid = startCommand({"sweep", mesh_, "--param", "eps-s=0.002,0.004", "--out",
                                  dir_.file("s"), "--jobs", "2"},
                                 errFile);
  const std::string log1 = dir_.file("s/runs/p000.log"), log2 = dir_.file("s/runs/p001.log");
  auto bothLogs = [&](const std::string& text) {
    return waitFor([&] {
      return testing::readText(log1).find(text) != std::string::npos &&
             testing::readText(log2).find(text) != std::string::npos;
    }, pid);
  };
  ASSERT_TRUE(bothLogs("load done")) << testing::readText(errFile);
  const std::vector<pid_t> runs = childrenOf(pid);
  EXPECT_EQ(runs.size(), 2u);
  ::kill(pid, SIGTERM);
  EXPECT_TRUE(bothLogs("stopping after the current step"));
  ::kill(pid, SIGTERM);
  EXPECT_EQ(waitExit(pid), 143);  // ended by the signal
  const auto t0 = std::chrono::steady_clock::now();
  for (pid_t r : runs) {
    while (!ended(r) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(5))
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    EXPECT_TRUE(ended(r)) << r;
  }
  EXPECT_FALSE(hasEntry(dir_.file("s/runs"), ".tmp-"));
}

}  // namespace
}  // namespace rotpatch
