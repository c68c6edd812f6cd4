#include "vdt/core/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>

#include "vdt/core/error.hpp"
#include "vdt/core/file_rules.hpp"

namespace vdt {

namespace {

// Permissions of a new file (before the umask).
constexpr mode_t kFileMode = 0644;
// Attempts at finding an unused temporary name before giving up.
constexpr int kNameAttempts = 100;

std::string directory_of(const std::string& path) {
  const size_t slash = path.rfind('/');
  if (slash == std::string::npos)
    return ".";
  return slash == 0 ? "/" : path.substr(0, slash);
}

[[noreturn]] void fail(const std::string& path, const std::string& what, int err) {
  throw InputError({path}, what + ": " + std::strerror(err));
}

// A fresh name beside `path`, "PATH.tmp.XXXXXXXX" with random hex.
std::string temporary_name(const std::string& path) {
  static thread_local std::mt19937_64 rng{std::random_device{}()};
  char suffix[24];
  std::snprintf(suffix, sizeof suffix, ".tmp.%016llx", static_cast<unsigned long long>(rng()));
  return path + suffix;
}

// Length of a temporary name's random part: 16 hex digits.
constexpr size_t kTemporarySuffixDigits = 16;

// The fault-injection hook (internal::set_file_step_hook), or null.
internal::FileStepHook g_step_hook = nullptr;

// Announces a step to the hook, if any.
void step(const char* what, const std::string& path) {
  if (g_step_hook != nullptr)
    g_step_hook(what, path);
}

// Whether `name` is `base` + ".tmp." + 16 hex digits: a temporary of ours.
bool is_temporary_of(const std::string& name, const std::string& base) {
  const std::string prefix = base + ".tmp.";
  if (name.size() != prefix.size() + kTemporarySuffixDigits || name.compare(0, prefix.size(), prefix))
    return false;
  return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(prefix.size()), name.end(),
                     [](char c) { return std::isxdigit(static_cast<unsigned char>(c)) != 0; });
}

// Removes the temporaries a killed writer of `path` left beside it (named
// temporaries and the backups of write_files_atomically).
void remove_leftover_temporaries(const std::string& path) {
  namespace fs = std::filesystem;
  const std::string base = fs::path(path).filename().string();
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(directory_of(path), ec)) {
    const std::string name = e.path().filename().string();
    if (is_temporary_of(name, base) && e.is_regular_file(ec) && !e.is_symlink(ec))
      ::unlink(e.path().c_str());
  }
}

// Writes all of `data` to `fd`.
void write_all(int fd, std::string_view data, const std::string& path) {
  size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0 && errno == EINTR)
      continue;
    if (n < 0)
      fail(path, "write failed", errno);
    done += static_cast<size_t>(n);
  }
}

}  // namespace

namespace internal {

void keep_permissions(int fd, const std::string& path) {
  // A file replaced keeps its permissions (a 0600 output stays 0600).
  struct stat old {};
  if (::lstat(path.c_str(), &old) == 0 && S_ISREG(old.st_mode) &&
      ::fchmod(fd, old.st_mode & 07777) != 0)
    fail(path, "cannot keep the permissions", errno);
}

void set_file_step_hook(FileStepHook hook) {
  g_step_hook = hook;
}

TemporaryFile create_temporary(const std::string& path) {
  check_output_path(path);
  remove_leftover_temporaries(path);
  // An unnamed O_TMPFILE first: nothing is left behind if the process dies.
  const int anonymous =
      ::open(directory_of(path).c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, kFileMode);
  if (anonymous >= 0)
    return {anonymous, ""};
  for (int i = 0; i < kNameAttempts; ++i) {
    const std::string tmp = temporary_name(path);
    // O_EXCL: never an existing file, and never through a symlink at the name.
    const int fd =
        ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, kFileMode);
    if (fd < 0 && errno == EEXIST)
      continue;
    if (fd < 0)
      fail(path, "cannot write", errno);
    return {fd, tmp};
  }
  throw InputError({path}, "cannot write: no free temporary name");
}

std::string finish_temporary(TemporaryFile& file, const std::string& path) {
  keep_permissions(file.fd, path);
  if (::fsync(file.fd) != 0)
    fail(path, "write failed", errno);
  if (file.name.empty()) {
    // Give the unnamed file a fresh name beside the target.
    const std::string proc = "/proc/self/fd/" + std::to_string(file.fd);
    for (int i = 0; i < kNameAttempts && file.name.empty(); ++i) {
      const std::string tmp = temporary_name(path);
      step("link", tmp);
      if (::linkat(AT_FDCWD, proc.c_str(), AT_FDCWD, tmp.c_str(), AT_SYMLINK_FOLLOW) == 0)
        file.name = tmp;
      else if (errno != EEXIST)
        fail(path, "cannot name the written file", errno);
    }
  }
  ::close(file.fd);
  file.fd = -1;
  if (file.name.empty())
    throw InputError({path}, "cannot write: no free temporary name");
  return file.name;
}

void discard_temporary(TemporaryFile& file) {
  if (file.fd >= 0)
    ::close(file.fd);
  if (!file.name.empty())
    ::unlink(file.name.c_str());
  file = {};
}

}  // namespace internal

namespace {

// A temporary file holding `contents`, named beside `path`; returns its name.
std::string write_temporary(const std::string& path, const std::string& contents) {
  internal::TemporaryFile file = internal::create_temporary(path);
  try {
    write_all(file.fd, contents, path);
    return internal::finish_temporary(file, path);
  } catch (...) {
    internal::discard_temporary(file);
    throw;
  }
}

}  // namespace

void rename_into_place(const std::string& written, const std::string& path) {
  check_output_path(path);
  // By descriptor, never through a symlink put at `written` meanwhile.
  const int fd = ::open(written.c_str(), O_RDONLY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0)
    fail(written, "cannot open the written file", errno);
  try {
    internal::keep_permissions(fd, path);
  } catch (...) {
    ::close(fd);
    throw;
  }
  ::close(fd);
  step("rename", path);
  if (std::rename(written.c_str(), path.c_str()) != 0)
    fail(path, "cannot rename " + written + " over it", errno);
  remember_output(path);
}

void write_file_atomically(const std::string& path, const std::string& contents) {
  write_files_atomically({{path, contents}});
}

void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files) {
  // Every temporary first: a failure here changes no target.
  std::vector<std::string> temporaries;
  try {
    for (const auto& [path, contents] : files)
      temporaries.push_back(write_temporary(path, contents));
  } catch (...) {
    for (const std::string& tmp : temporaries)
      ::unlink(tmp.c_str());
    throw;
  }

  // Keep a hard link to each old target, so that a failed rename can be undone.
  std::vector<std::string> backups(files.size());
  const auto cleanup = [&](size_t from) {
    for (size_t k = from; k < files.size(); ++k)
      ::unlink(temporaries[k].c_str());
    for (const std::string& b : backups)
      if (!b.empty())
        ::unlink(b.c_str());
  };
  for (size_t k = 0; k < files.size() && files.size() > 1; ++k) {
    struct stat st {};
    if (::lstat(files[k].first.c_str(), &st) != 0 || !S_ISREG(st.st_mode))
      continue;
    for (int i = 0; i < kNameAttempts && backups[k].empty(); ++i) {
      const std::string b = temporary_name(files[k].first);
      step("link", b);
      if (::link(files[k].first.c_str(), b.c_str()) == 0)
        backups[k] = b;
      else if (errno != EEXIST)
        break;
    }
  }

  // Rename in turn; on a failure put back what was already replaced.
  for (size_t k = 0; k < files.size(); ++k) {
    step("rename", files[k].first);
    if (std::rename(temporaries[k].c_str(), files[k].first.c_str()) == 0)
      continue;
    const int err = errno;
    for (size_t done = 0; done < k; ++done) {
      if (!backups[done].empty())
        std::rename(backups[done].c_str(), files[done].first.c_str());
      else
        ::unlink(files[done].first.c_str());
    }
    cleanup(k);
    fail(files[k].first, "rename failed", err);
  }
  cleanup(files.size());
  for (const auto& [path, contents] : files)
    remember_output(path);
}

}  // namespace vdt

namespace vdt {

AtomicFileWriter::AtomicFileWriter(std::string path)
    : path_(std::move(path)), file_(internal::create_temporary(path_)) {
  buffer_.reserve(kBufferBytes);
}

AtomicFileWriter::~AtomicFileWriter() {
  internal::discard_temporary(file_);
}

void AtomicFileWriter::write(std::string_view data) {
  assert(file_.fd >= 0 && "write() after commit()");
  buffer_.append(data);
  if (buffer_.size() >= kBufferBytes)
    flush();
}

void AtomicFileWriter::flush() {
  write_all(file_.fd, buffer_, path_);
  buffer_.clear();
}

void AtomicFileWriter::commit() {
  flush();
  const std::string tmp = internal::finish_temporary(file_, path_);
  step("rename", path_);
  if (std::rename(tmp.c_str(), path_.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    file_.name.clear();
    fail(path_, "rename failed", err);
  }
  file_.name.clear();
  remember_output(path_);
}

}  // namespace vdt
