#include "vdt/program/journal.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cassert>
#include <cerrno>
#include <cstring>
#include <utility>

#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_json.hpp"

namespace vdt {

namespace {

constexpr const char* kFormat = "vdt-journal";
constexpr int kVersion = 2;

}  // namespace

JournalWriter::~JournalWriter() {
  close();
}

JournalWriter::JournalWriter(JournalWriter&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)),
      path_(std::move(other.path_)),
      line_(std::move(other.line_)) {}

JournalWriter& JournalWriter::operator=(JournalWriter&& other) noexcept {
  if (this != &other) {
    close();
    fd_ = std::exchange(other.fd_, -1);
    path_ = std::move(other.path_);
    line_ = std::move(other.line_);
  }
  return *this;
}

void JournalWriter::open(const std::string& path, const Program& header) {
  close();
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError({path}, std::string("cannot create journal: ") + std::strerror(errno));
  fd_ = fd;
  path_ = path;
  // Header line: the program's fields that do not change while teaching.
  line_.clear();
  line_.append("{\"format\":\"vdt-journal\",\"version\":2,\"units\":");
  line_.append(internal::units_json());
  line_.append(",\"robot\":{\"name\":");
  internal::append_json_string(line_, header.robot_name);
  line_.append(",\"hash\":");
  internal::append_json_string(line_, header.robot_hash);
  line_.append(",\"tool_length\":");
  internal::append_number(line_, m_to_mm(header.tool_length), internal::kLengthDecimals);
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
  internal::append_waypoint_json(line_, waypoint);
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

JournalRecovery recover_journal(const std::string& path) {
  const std::string text = read_text_file(path);
  JournalRecovery out;
  Program& p = out.program;
  RobotModel model;
  int version = kVersion;
  size_t pos = 0;
  int line_no = 0;
  while (pos < text.size()) {
    // Split off one line; a last line without '\n' is a torn write.
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      if (line_no == 0)
        throw InputError({path, 1}, "torn header line: the journal has no complete header");
      out.truncated_last_line = true;
      break;
    }
    ++line_no;
    const std::string line = text.substr(pos, end - pos);
    pos = end + 1;
    const Json j = parse_json(line, {path, line_no});
    if (line_no == 1) {
      // Header.
      const JsonReader r(j, {path, line_no});
      const std::string format = r.string("format");
      if (format != kFormat)
        r.fail("format", "expected \"vdt-journal\", got \"" + format + "\"");
      version = r.integer("version");
      if (version != kVersion && version != 1)
        r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1 or 2");
      internal::check_program_units(r);
      internal::parse_robot_header(r, p);
      p.source = r.string("source");
      internal::parse_scene(r, p);
      r.finish();
      model = internal::load_program_robot(p, {path, line_no});
      continue;
    }
    // A waypoint or an event line.
    const JsonReader r(j, {path, line_no});
    if (j.size() != 1 || !(j.contains("waypoint") || j.contains("event")))
      throw InputError({path, line_no}, "expected {\"waypoint\": {...}} or {\"event\": {...}}");
    if (j.contains("waypoint")) {
      Waypoint w = internal::parse_waypoint(j["waypoint"], r.at("waypoint"));
      // Version 1 turned J1 the other way.
      if (version == 1)
        internal::convert_v1_joints(w.q);
      internal::check_waypoint_tcp(w, model, r.at("waypoint"));
      if (!p.waypoints.empty() && w.t < p.waypoints.back().t)
        throw InputError(r.at("waypoint.t"), "time " + std::to_string(w.t) +
                                                 " s is before the previous waypoint's " +
                                                 std::to_string(p.waypoints.back().t) + " s");
      out.last_time = w.t;
      p.waypoints.push_back(std::move(w));
    } else {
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
  }
  if (line_no == 0)
    throw InputError({path}, "empty journal: no header line");
  out.lines_read = line_no;
  return out;
}

}  // namespace vdt
