#pragma once
// Runs the `thicken` command line as a user would, for the regression tests.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace thicken::test {

namespace fs = std::filesystem;

struct Result {
  int exit_code;
  std::string output;  // stdout and stderr
};

// The command line of cli (the shipping `thicken` unless told), with the environment's
// assignments put before it.
inline Result run_cli(const std::string& args, const std::string& environment = "",
                      const std::string& cli = THICKEN_CLI) {
  const fs::path log =
      fs::temp_directory_path() / ("thicken_cli_" + std::to_string(::getpid()) + ".log");
  const std::string cmd = (environment.empty() ? "" : environment + " ") + cli + " " + args +
                          " > " + log.string() + " 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(log);
  std::stringstream ss;
  ss << in.rdbuf();
  fs::remove(log);
  return {WEXITSTATUS(status), ss.str()};
}

// The command line built with the failure tests' hook, given THICKEN_FAULT=fault (e.g.
// "nan_rhs@0.1": every right-hand side from that strain on is a NaN).
inline Result run_cli_with_fault(const std::string& args, const std::string& fault) {
  return run_cli(args, "THICKEN_FAULT=" + fault, THICKEN_CLI_TEST_HOOKS);
}

// Registers a scratch directory for removal when the test program ends (test_directories.cpp).
void remove_at_exit(const fs::path& dir);

// An empty scratch directory, removed at the end of the test program unless a test failed.
inline fs::path fresh_dir(const std::string& name) {
  const fs::path d =
      fs::temp_directory_path() / ("thicken_test_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  remove_at_exit(d);
  return d;
}

// A file's whole content.
inline std::string read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// `thicken ARGS` in the background, its output going to log; returns its pid.
inline pid_t start_cli(const std::string& args, const fs::path& log) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::freopen(log.c_str(), "w", stdout);
    ::dup2(::fileno(stdout), 2);
    const std::string cmd = std::string("exec ") + THICKEN_CLI + " " + args;
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// The exit code of a process started by start_cli (128 + the signal if one ended it).
inline int wait_exit_code(pid_t pid) {
  int status = 0;
  ::waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

}  // namespace thicken::test
