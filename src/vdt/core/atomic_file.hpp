#pragma once
/// Crash-safe file output (docs/conventions habit 14): every file is written
/// to a temporary file created exclusively beside its target (never through a
/// symlink, never over an existing file), flushed to disk and renamed over the
/// target. The rename replaces a symlink at the target instead of writing
/// through it.

#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace vdt {

/// Writes `contents` to `path` atomically: a reader (or a crash) sees either
/// the old file or the whole new one. The target must pass
/// check_output_path (file_rules.hpp); a regular file it replaces keeps its
/// permissions; temporaries an earlier, killed write of `path` left beside it
/// are removed. Where the file system allows it the
/// temporary file has no name until it is complete (O_TMPFILE), so a process
/// killed mid-write leaves nothing behind. Throws InputError when the
/// directory is not writable or the write fails.
void write_file_atomically(const std::string& path, const std::string& contents);

/// Writes a set of files that belong together (a program and its
/// .meta.json) so that all of them change or none does: every file is written
/// to its temporary first, then they are renamed in turn, and when a rename
/// fails the files already replaced are restored from their old contents.
/// (A kill between two renames can still leave a mix, which a failure
/// cannot: an export's .meta.json therefore records the SHA-256 of its
/// program, and workflow::read_export_meta treats one that does not match
/// as stale. The next write removes the temporaries a kill left.)
void write_files_atomically(const std::vector<std::pair<std::string, std::string>>& files);

/// Renames `written` (a file this run has just written in full beside
/// `path`, such as a recording's PATH.partial) over `path` by the same rules:
/// `path` must pass check_output_path, a regular file it replaces keeps its
/// permissions, and a symlink at `path` is replaced, not written through.
/// Throws InputError naming the path that failed.
void rename_into_place(const std::string& written, const std::string& path);

namespace internal {
/// Gives the file open at `fd` the permissions of the regular file at
/// `path` that it is about to replace (none when there is none). Throws
/// InputError naming `path` when it cannot.
void keep_permissions(int fd, const std::string& path);

/// Called with "link" or "rename" and the path about to be made, before
/// each link(2) and rename(2) of a write: a fault-injection hook for tests
/// that kill the process at each step. Null (the default) calls nothing.
using FileStepHook = void (*)(const char* step, const std::string& path);
void set_file_step_hook(FileStepHook hook);

/// A temporary file being written: its descriptor and its name (empty while
/// it is an unnamed O_TMPFILE).
struct TemporaryFile {
  int fd = -1;
  std::string name;
};
TemporaryFile create_temporary(const std::string& path);
/// Flushes to disk, names the file beside `path` when unnamed, closes it;
/// returns its name.
std::string finish_temporary(TemporaryFile& file, const std::string& path);
/// Closes and removes it.
void discard_temporary(TemporaryFile& file);
}  // namespace internal

/// A file written piece by piece and made visible at once, as
/// write_file_atomically does for a whole string: for outputs too large to
/// hold in memory (a program of a million waypoints). Nothing appears at
/// `path` until commit(); destroying the writer before that leaves the old
/// file as it was and no temporary behind.
class AtomicFileWriter {
 public:
  /// Creates the temporary beside `path`; throws InputError when it cannot.
  explicit AtomicFileWriter(std::string path);
  ~AtomicFileWriter();
  AtomicFileWriter(const AtomicFileWriter&) = delete;
  AtomicFileWriter& operator=(const AtomicFileWriter&) = delete;

  /// Appends `data` (buffered).
  void write(std::string_view data);
  /// Writes the rest, flushes to disk and renames over `path`.
  void commit();

 private:
  /// Bytes gathered before one write(2).
  static constexpr size_t kBufferBytes = 256 * 1024;
  void flush();
  std::string path_;
  internal::TemporaryFile file_;
  std::string buffer_;
};

}  // namespace vdt
