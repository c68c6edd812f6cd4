#pragma once
// A child process for tests (vdt itself, or a browser) with its stdout and
// stderr in files that can be read while it runs. Header-only: VDT_CLI_PATH
// is the test target's.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "vdt/core/json_reader.hpp"

namespace vdt::test {

class ChildProcess {
 public:
  /// Starts `program` with `args`; output in DIR/NAME.out and DIR/NAME.err.
  /// With `own_group` the child leads a process group of its own, so that
  /// signal() reaches the helpers it starts (a browser's).
  ChildProcess(const std::string& program, const std::vector<std::string>& args,
               const std::filesystem::path& dir, const std::string& name, bool own_group = false)
      : out_(dir / (name + ".out")), err_(dir / (name + ".err")), group_(own_group) {
    // The files exist before the child runs, so they can be read at once.
    const int out = ::open(out_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    const int err = ::open(err_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    pid_ = ::fork();
    if (pid_ == 0) {
      if (own_group)
        ::setpgid(0, 0);
      ::dup2(out, 1);
      ::dup2(err, 2);
      std::vector<char*> argv{const_cast<char*>(program.c_str())};
      for (const std::string& a : args)
        argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(program.c_str(), argv.data());
      ::_exit(127);
    }
    if (own_group)
      ::setpgid(pid_, pid_);
    ::close(out);
    ::close(err);
  }
  ~ChildProcess() {
    if (pid_ > 0 && code_ < -1) {
      signal(SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
  }
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  /// Waits (at most `seconds`) until stderr matches `pattern`; its first
  /// group (or the whole match). A test failure and "" when it never does.
  std::string wait_for_stderr(const std::string& pattern, double seconds = 10) {
    const std::regex re(pattern);
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(seconds));
    while (std::chrono::steady_clock::now() < deadline) {
      std::smatch m;
      const std::string err = read_text_file(err_.string(), kMaxLogBytes);
      if (std::regex_search(err, m, re))
        return m.size() > 1 ? m[1].str() : m[0].str();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    ADD_FAILURE() << "stderr never matched " << pattern << ": " << err();
    return "";
  }
  /// Sends `sig` to the child (and its group when it has its own).
  void signal(int sig) { ::kill(group_ ? -pid_ : pid_, sig); }
  /// Waits for the exit; the exit code (-1 when killed by a signal).
  int wait() {
    int status = 0;
    ::waitpid(pid_, &status, 0);
    code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return code_;
  }
  std::string out() const { return read_text_file(out_.string(), kMaxLogBytes); }
  std::string err() const { return read_text_file(err_.string(), kMaxLogBytes); }

 private:
  // A browser's log can be long [bytes].
  static constexpr size_t kMaxLogBytes = size_t{64} << 20;
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  int code_ = -2;
  bool group_ = false;
};

/// The build's vdt as a child process.
class VdtProcess : public ChildProcess {
 public:
  VdtProcess(const std::vector<std::string>& args, const std::filesystem::path& dir,
             const std::string& name)
      : ChildProcess(VDT_CLI_PATH, args, dir, name) {}
};

}  // namespace vdt::test
