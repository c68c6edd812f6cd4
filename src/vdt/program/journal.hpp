#pragma once
/// The teaching journal: a JSON Lines file appended while teaching, so that a
/// crash loses at most the line being written. The first line is a header
/// (robot, tool length, scene, source); each further line is one waypoint
/// `{"waypoint": {...}}` or one gripper event `{"event": {...}}`, in the
/// program file's own form (mm, deg, s). Each line goes out with a single
/// write(2), so a killed process leaves whole lines and at most one torn last
/// line. Format "vdt-journal" version 2 (J1 in the drive unit's sense); a
/// version-1 journal is recovered by negating each waypoint's J1. There is no fsync per line: a
/// power loss may lose what the kernel had not yet written back.

#include <string>

#include "vdt/program/program.hpp"

namespace vdt {

/// Appends a journal. Not copyable; movable. The destructor closes the file.
class JournalWriter {
 public:
  JournalWriter() = default;
  ~JournalWriter();
  JournalWriter(const JournalWriter&) = delete;
  JournalWriter& operator=(const JournalWriter&) = delete;
  JournalWriter(JournalWriter&& other) noexcept;
  JournalWriter& operator=(JournalWriter&& other) noexcept;

  /// Creates the journal at `path` and writes the header line from
  /// `header`'s robot name, hash, tool length, scene and source; its
  /// waypoints and events are not written. The file must not exist yet
  /// (O_EXCL, no symlink followed), so a journal never replaces an input or
  /// another session's journal. Throws InputError when the file exists or
  /// cannot be created.
  void open(const std::string& path, const Program& header);
  /// Appends one waypoint line. Reuses an internal buffer: no allocation once
  /// the buffer has grown. Throws InputError when the write fails.
  void append_waypoint(const Waypoint& waypoint);
  /// Appends one gripper-event line (`event.waypoint` indexes the waypoints
  /// appended so far).
  void append_event(const GripperEvent& event);
  /// Closes the file; appending afterwards is a programming error.
  void close();
  /// With `remove` true, the journal file is deleted when the writer is
  /// destroyed: the run ended, with success or with an error, and the
  /// journal is no longer needed. A killed process runs no destructor, so its
  /// journal stays for recover_journal.
  void remove_when_done(bool remove) { remove_when_done_ = remove; }
  /// Whether a journal is open.
  bool is_open() const { return fd_ >= 0; }

 private:
  void write_line();
  int fd_ = -1;
  std::string path_;
  std::string line_;  ///< the line being assembled, reused
  std::vector<bool> prismatic_;  ///< per joint: prismatic, written in mm (the header's)
  bool remove_when_done_ = false;
};

/// What recover_journal found.
struct JournalRecovery {
  Program program;                   ///< the header plus every complete waypoint and event line
  int lines_read = 0;                ///< complete lines read, the header included
  double last_time = 0;              ///< t of the last waypoint or event recovered [s]; 0 when none
  bool truncated_last_line = false;  ///< a torn last line (no final newline) was dropped
};

/// Rebuilds the program from a journal, read line by line (each at most the
/// bound on a scene file, kMaxTextFileBytes). A last line without its newline is a
/// torn write: it is dropped and reported. Anything else that is wrong -- a bad
/// header, a malformed or invalid line anywhere, times going backwards, an
/// event for a waypoint not yet written, a tcp that disagrees with its joints
/// -- throws InputError naming the file and line. The result is a valid
/// program (program_from_json would accept its JSON).
JournalRecovery recover_journal(const std::string& path);

}  // namespace vdt
