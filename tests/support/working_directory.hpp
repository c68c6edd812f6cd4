#pragma once
// The process's working directory moved into a folder for the length of a
// scope (for checking what a library leaves in the working directory).

#include <filesystem>

namespace vdt::test {

/// Makes `dir` the working directory; the old one is restored on destruction.
class ScopedWorkingDirectory {
 public:
  explicit ScopedWorkingDirectory(const std::filesystem::path& dir)
      : old_(std::filesystem::current_path()) {
    std::filesystem::current_path(dir);
  }
  ~ScopedWorkingDirectory() { std::filesystem::current_path(old_); }
  ScopedWorkingDirectory(const ScopedWorkingDirectory&) = delete;
  ScopedWorkingDirectory& operator=(const ScopedWorkingDirectory&) = delete;

 private:
  std::filesystem::path old_;
};

}  // namespace vdt::test
