#pragma once
/// Crash-safe file output.

#include <string>

namespace vdt {

/// Writes `contents` to `path` atomically: a temporary file beside it is
/// written, flushed to disk and renamed over `path`, so a reader (or a crash)
/// sees either the old file or the whole new one. Throws InputError when the
/// directory is not writable.
void write_file_atomically(const std::string& path, const std::string& contents);

}  // namespace vdt
