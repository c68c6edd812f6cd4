#include "vdt/program/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <utility>

#include "vdt/core/file_rules.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_json.hpp"

namespace vdt {

namespace {

constexpr const char* kFormat = "vdt-journal";
// Version 3 (issue 24): close events carry GP's force, as in the program file.
constexpr int kVersion = 4;
// Permissions of a new journal (before the umask).
constexpr mode_t kFileMode = 0644;
// Longest journal line read back [bytes]: the header embeds the scene, which
// is at most this long (kMaxTextFileBytes); waypoint lines are about 250 bytes.
constexpr size_t kMaxLineBytes = kMaxTextFileBytes;

}  // namespace

JournalWriter::~JournalWriter() {
  close();
  if (remove_when_done_ && !path_.empty())
    ::unlink(path_.c_str());
}

JournalWriter::JournalWriter(JournalWriter&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::exchange(other.path_, std::string())),
      line_(std::move(other.line_)),
      remove_when_done_(std::exchange(other.remove_when_done_, false)) {}

JournalWriter& JournalWriter::operator=(JournalWriter&& other) noexcept {
  if (this != &other) {
    close();
    if (remove_when_done_ && !path_.empty())
      ::unlink(path_.c_str());
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::exchange(other.path_, std::string());
    line_ = std::move(other.line_);
    remove_when_done_ = std::exchange(other.remove_when_done_, false);
  }
  return *this;
}

void JournalWriter::open(const std::string& path, const Program& header) {
  close();
  path_.clear();
  // A new file only: never over an existing one (an input, an old journal),
  // never through a symlink at the name.
  const int fd = ::open(path.c_str(),
                        O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_APPEND | O_CLOEXEC, kFileMode);
  if (fd < 0 && errno == EEXIST)
    throw InputError({path},
                     "cannot create journal: the file exists (recover it with --recover, "
                     "or remove it, or choose another --journal)");
  if (fd < 0)
    throw InputError({path}, std::string("cannot create journal: ") + std::strerror(errno));
  fd_ = fd;
  path_ = path;
  // Header line: the program's fields that do not change while teaching.
  line_.clear();
  line_.append("{\"format\":\"vdt-journal\",\"version\":");
  line_.append(std::to_string(kVersion));
  line_.append(",\"units\":");
  line_.append(internal::units_json());
  line_.append(",\"robot\":{\"name\":");
  internal::append_json_string(line_, header.robot_name);
  line_.append(",\"hash\":");
  internal::append_json_string(line_, header.robot_hash);
  line_.append(",\"tool_length\":");
  internal::append_number(line_, m_to_mm(header.tool_length), internal::kLengthDecimals);
  if (!header.robot_urdf.empty()) {
    line_.append(",\"urdf\":");
    internal::append_json_string(line_, header.robot_urdf);
    line_.append(",\"tool_link\":");
    internal::append_json_string(line_, header.tool_link);
  }
  prismatic_ = header.joint_prismatic;
  line_.append("},\"source\":");
  internal::append_json_string(line_, header.source);
  line_.append(",\"scene\":");
  line_.append(header.scene.dump());
  line_.append("}\n");
  write_line();
}

void JournalWriter::append_waypoint(const Waypoint& waypoint) {
  assert(is_open());
  line_.clear();
  line_.append("{\"waypoint\":");
  internal::append_waypoint_json(line_, waypoint, prismatic_);
  line_.append("}\n");
  write_line();
}

void JournalWriter::append_event(const GripperEvent& event) {
  assert(is_open());
  line_.clear();
  line_.append("{\"event\":");
  internal::append_event_json(line_, event);
  line_.append("}\n");
  write_line();
}

void JournalWriter::write_line() {
  // One write(2) per line (O_APPEND); loop only on a short write or EINTR.
  size_t done = 0;
  while (done < line_.size()) {
    const ssize_t n = ::write(fd_, line_.data() + done, line_.size() - done);
    if (n < 0) {
      if (errno == EINTR)
        continue;
      throw InputError({path_}, std::string("journal write failed: ") + std::strerror(errno));
    }
    done += static_cast<size_t>(n);
  }
}

void JournalWriter::close() {
  if (fd_ >= 0)
    ::close(fd_);
  fd_ = -1;
}

namespace {

// Reads the header line into `p` and its format version into `version`;
// returns the robot it names.
RobotModel read_header_line(const Json& j, const InputLocation& where, Program& p, int& version) {
  const JsonReader r(j, where);
  const std::string format = r.string("format");
  if (format != kFormat)
    r.fail("format", "expected \"vdt-journal\", got \"" + format + "\"");
  version = r.integer("version");
  if (version < 1 || version > kVersion)
    r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1 to " +
                          std::to_string(kVersion));
  internal::check_program_units(r);
  internal::parse_robot_header(r, p);
  p.source = r.string("source");
  internal::parse_scene(r, p);
  r.finish();
  return internal::load_program_robot(p, where);
}

// Adds one waypoint or event line of a journal of format `version` to the recovery.
void read_body_line(const Json& j, const InputLocation& where, const RobotModel& model,
                    int version, JournalRecovery& out) {
  Program& p = out.program;
  const JsonReader r(j, where);
  if (j.size() != 1 || !(j.contains("waypoint") || j.contains("event")))
    throw InputError(where, "expected {\"waypoint\": {...}} or {\"event\": {...}}");
  if (j.contains("waypoint")) {
    Waypoint w = internal::parse_waypoint(j["waypoint"], r.at("waypoint"));
    internal::finish_waypoint(w, version, model, r.at("waypoint"));
    if (!p.waypoints.empty() && w.t < p.waypoints.back().t)
      throw InputError(r.at("waypoint.t"), "time " + std::to_string(w.t) +
                                               " s is before the previous waypoint's " +
                                               std::to_string(p.waypoints.back().t) + " s");
    out.last_time = w.t;
    p.waypoints.push_back(std::move(w));
    return;
  }
  GripperEvent e = internal::parse_event(j["event"], r.at("event"));
  if (e.waypoint < 0 || e.waypoint >= static_cast<int>(p.waypoints.size()))
    throw InputError(r.at("event.waypoint"),
                     "waypoint index " + std::to_string(e.waypoint) + " not yet written (" +
                         std::to_string(p.waypoints.size()) + " waypoints so far)");
  if (!p.events.empty() && (e.t < p.events.back().t || e.waypoint < p.events.back().waypoint))
    throw InputError(r.at("event"), "event out of order (earlier than the previous event)");
  out.last_time = std::max(out.last_time, e.t);
  p.events.push_back(std::move(e));
}

}  // namespace

JournalRecovery recover_journal(const std::string& path) {
  InputFileStream in(path);
  JournalRecovery out;
  RobotModel model;
  int version = kVersion;
  std::string line;
  int line_no = 0;
  // Line by line, each at most kMaxLineBytes: memory stays bounded whatever the file.
  for (;;) {
    const LineRead got = read_bounded_line(in, line, kMaxLineBytes);
    if (got == LineRead::End)
      break;
    if (got == LineRead::Last) {
      // A last line without '\n' is a torn write.
      if (line_no == 0)
        throw InputError({path, 1}, "torn header line: the journal has no complete header");
      out.truncated_last_line = true;
      break;
    }
    ++line_no;
    const InputLocation where{path, line_no};
    if (got == LineRead::TooLong)
      throw InputError(where, "line longer than " + std::to_string(kMaxLineBytes) + " bytes");
    const Json j = parse_json(line, where);
    if (line_no == 1) {
      model = read_header_line(j, where, out.program, version);
      internal::set_program_arm_timing(out.program, model);
    } else
      read_body_line(j, where, model, version, out);
  }
  if (in.bad())
    throw InputError({path, line_no + 1}, "read error");
  if (line_no == 0)
    throw InputError({path}, "empty journal: no header line");
  out.lines_read = line_no;
  return out;
}

}  // namespace vdt
