// Ctrl-C: a real SIGINT sent to a running `rotpatch run` stops it with exit code 130, one line
// saying so, and no half-written output: the output directory is absent (or, if it held a
// previous run, unchanged) and no staging directory is left beside it.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <gtest/gtest.h>
#include <thread>

#include "tests/support/test_support.h"

namespace rotpatch {
namespace {

using testing::TempDir;

// Starts `rotpatch run MESH --out OUT` with stderr into errFile; returns its pid.
pid_t startRun(const std::string& mesh, const std::string& out, const std::string& errFile) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(errFile.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    const std::string cli = testing::cliPath();
    ::execl(cli.c_str(), cli.c_str(), "run", mesh.c_str(), "--out", out.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Waits until `text` appears in the file (true) or the process ended or 120 s passed (false).
bool waitForText(const std::string& file, const std::string& text, pid_t pid) {
  const auto t0 = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() - t0 < std::chrono::seconds(120)) {
    if (testing::readText(file).find(text) != std::string::npos) return true;
    int status;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return false;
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
  // Sends SIGINT once the run has loaded its input and entered the method's stages.
  int interruptRun(const std::string& out, std::string& err) {
    const std::string errFile = dir_.file("err.txt");
    const pid_t pid = startRun(mesh_, out, errFile);
    EXPECT_TRUE(waitForText(errFile, "load done", pid)) << testing::readText(errFile);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ::kill(pid, SIGINT);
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

}  // namespace
}  // namespace rotpatch
