#pragma once
// A vdt process running in the background for a test (a listener, an
// emulator, a session to be signalled), with its stdout and stderr in files.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <vector>

namespace vdt::test {

/// Starts `vdt ARGS` (the build's vdt) at construction; kills it (SIGKILL)
/// on destruction unless it has been waited for.
class VdtProcess {
 public:
  /// stdout and stderr go to DIR/NAME.out and DIR/NAME.err, which exist
  /// before the child runs.
  VdtProcess(const std::vector<std::string>& args, const std::filesystem::path& dir,
             const std::string& name);
  ~VdtProcess();
  VdtProcess(const VdtProcess&) = delete;
  VdtProcess& operator=(const VdtProcess&) = delete;

  /// Waits (at most `seconds`) until stderr matches the regular expression
  /// `pattern`; returns its first group (or the whole match), or "" after
  /// adding a test failure.
  std::string wait_for_stderr(const std::string& pattern, double seconds = 10);
  /// Waits (at most `seconds`) for the first complete line of stdout; "" after
  /// adding a test failure.
  std::string wait_for_first_line(double seconds = 10);
  /// Sends signal `sig`.
  void signal(int sig);
  /// Waits for the exit; the exit code (-1 when killed by a signal).
  int wait();
  std::string out() const;
  std::string err() const;
  pid_t pid() const { return pid_; }

 private:
  std::filesystem::path out_, err_;
  pid_t pid_ = -1;
  int code_ = -2;  // -2: not waited for
};

}  // namespace vdt::test
