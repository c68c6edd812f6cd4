#include "vdt/program/program_io.hpp"

#include <optional>

#include "vdt/core/atomic_file.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/json_stream.hpp"
#include "vdt/core/units.hpp"
#include "vdt/program/program_json.hpp"

namespace vdt {

using internal::round_decimals;

namespace {

constexpr const char* kFormat = "vdt-program";

nlohmann::ordered_json to_ordered(const nlohmann::json& value) {
  return nlohmann::ordered_json::parse(value.dump());
}

// Checks the order of times and the event indices of a program read from `file`.
void check_sequence(const Program& p, const std::string& file) {
  for (size_t i = 1; i < p.waypoints.size(); ++i) {
    if (p.waypoints[i].t < p.waypoints[i - 1].t)
      throw InputError({file, 0, "waypoints[" + std::to_string(i) + "].t"},
                       "time " + std::to_string(p.waypoints[i].t) +
                           " s is before the previous waypoint's " +
                           std::to_string(p.waypoints[i - 1].t) + " s (times must not decrease)");
  }
  for (size_t k = 0; k < p.events.size(); ++k) {
    const GripperEvent& e = p.events[k];
    const std::string field = "events[" + std::to_string(k) + "]";
    if (e.waypoint < 0 || e.waypoint >= static_cast<int>(p.waypoints.size()))
      throw InputError({file, 0, field + ".waypoint"},
                       "waypoint index " + std::to_string(e.waypoint) + " outside [0, " +
                           std::to_string(static_cast<int>(p.waypoints.size()) - 1) + "]");
    if (k > 0 && e.t < p.events[k - 1].t)
      throw InputError({file, 0, field + ".t"},
                       "time " + std::to_string(e.t) + " s is before the previous event's " +
                           std::to_string(p.events[k - 1].t) + " s (times must not decrease)");
    if (k > 0 && e.waypoint < p.events[k - 1].waypoint)
      throw InputError({file, 0, field + ".waypoint"},
                       "waypoint " + std::to_string(e.waypoint) +
                           " is before the previous event's " +
                           std::to_string(p.events[k - 1].waypoint) + " (events must be in order)");
  }
}

}  // namespace

nlohmann::ordered_json program_to_json(const Program& p) {
  using nlohmann::ordered_json;
  ordered_json j;
  j["format"] = kFormat;
  j["version"] = kProgramFormatVersion;
  j["units"] = {{"length", "mm"}, {"angle", "deg"}, {"time", "s"}};
  j["robot"] = {{"name", p.robot_name},
                {"hash", p.robot_hash},
                {"tool_length", round_decimals(m_to_mm(p.tool_length), internal::kLengthDecimals)}};
  if (!p.robot_urdf.empty()) {
    j["robot"]["urdf"] = p.robot_urdf;
    j["robot"]["tool_link"] = p.tool_link;
  }
  j["source"] = p.source;
  j["scene"] = to_ordered(p.scene);
  // Waypoints and events: the same text the journal writes, parsed back so the
  // two forms cannot drift apart.
  ordered_json waypoints = ordered_json::array();
  std::string buf;
  for (const Waypoint& w : p.waypoints) {
    buf.clear();
    internal::append_waypoint_json(buf, w, p.joint_prismatic);
    waypoints.push_back(ordered_json::parse(buf));
  }
  j["waypoints"] = std::move(waypoints);
  ordered_json events = ordered_json::array();
  for (const GripperEvent& e : p.events) {
    buf.clear();
    internal::append_event_json(buf, e);
    events.push_back(ordered_json::parse(buf));
  }
  j["events"] = std::move(events);
  return j;
}

namespace {

// Waypoints and events read while the file was parsed (load_program), with
// the line each waypoint ends on for the checks made once the header is known.
struct StreamedElements {
  std::vector<Waypoint> waypoints;
  std::vector<int> waypoint_lines;
  std::vector<GripperEvent> events;
  std::optional<InputError> error;  // the first bad element, thrown once the header is checked
};

// The header of a program document: format, version (returned), units,
// robot, source, scene.
int read_program_header(const JsonReader& r, Program& p) {
  const std::string format = r.string("format");
  if (format != kFormat)
    r.fail("format", "expected \"vdt-program\", got \"" + format + "\"");
  const int version = r.integer("version");
  if (version < 1 || version > kProgramFormatVersion)
    r.fail("version", "unsupported version " + std::to_string(version) + ", expected 1 to " +
                          std::to_string(kProgramFormatVersion));
  internal::check_program_units(r);
  internal::parse_robot_header(r, p);
  p.source = r.string("source");
  internal::parse_scene(r, p);
  return version;
}

// The array field `key` of the document (what the streaming parse left of it).
const Json& array_field(const JsonReader& r, const char* key) {
  const Json& value = r.raw(key);
  if (!value.is_array())
    r.fail(key, "expected an array, got " + describe_json(value));
  return value;
}

// Builds the program from its document; the waypoints and events are taken
// from `streamed` when the parse handed them over, else from the document.
Program program_from_document(const Json& json, const std::string& file_name,
                              StreamedElements* streamed) {
  const JsonReader r(json, {file_name});
  Program p;
  const int version = read_program_header(r, p);
  const RobotModel model = internal::load_program_robot(p, {file_name});
  internal::set_program_arm_timing(p, model);
  const Json& waypoints = array_field(r, "waypoints");
  const Json& events = array_field(r, "events");
  if (streamed && streamed->error)
    throw *streamed->error;
  if (streamed) {
    p.waypoints = std::move(streamed->waypoints);
    p.events = std::move(streamed->events);
  }
  p.waypoints.reserve(p.waypoints.size() + waypoints.size());
  for (size_t i = 0; i < waypoints.size(); ++i)
    p.waypoints.push_back(
        internal::parse_waypoint(waypoints[i], element_location({file_name}, "waypoints", i)));
  for (size_t k = 0; k < events.size(); ++k)
    p.events.push_back(
        internal::parse_event(events[k], element_location({file_name}, "events", k)));
  // Each waypoint converted from version 1 and checked against the forward kinematics.
  for (size_t i = 0; i < p.waypoints.size(); ++i) {
    const int line =
        streamed && i < streamed->waypoint_lines.size() ? streamed->waypoint_lines[i] : 0;
    internal::finish_waypoint(p.waypoints[i], version, model,
                              element_location({file_name, line}, "waypoints", i));
  }
  r.finish();
  check_sequence(p, file_name);
  return p;
}

}  // namespace

void set_program_robot(Program& program, const RobotModel& robot) {
  program.robot_name = robot.name;
  program.robot_hash = robot.content_hash;
  program.joint_prismatic = robot.joint_prismatic;
  program.joint_speed = robot.joint_speed;
  program.open_time = robot.go_time;
  if (robot.closed_form()) {
    program.joint_prismatic.clear();
    program.tool_length = robot.dims.tool_length;
    program.robot_urdf.clear();
    program.tool_link.clear();
    return;
  }
  // Any arm: T's distance from the tool link stands for the tool length.
  program.tool_length = robot.X_FT().translation().norm();
  program.robot_urdf = robot.source_path;
  program.tool_link = robot.components[robot.hand_index].name;
}

void copy_program_robot(const Program& from, Program& to) {
  to.robot_name = from.robot_name;
  to.robot_hash = from.robot_hash;
  to.tool_length = from.tool_length;
  to.robot_urdf = from.robot_urdf;
  to.tool_link = from.tool_link;
  to.joint_prismatic = from.joint_prismatic;
  to.joint_speed = from.joint_speed;
  to.open_time = from.open_time;
}

Program program_from_json(const nlohmann::json& json, const std::string& file_name) {
  return program_from_document(json, file_name, nullptr);
}

void save_program(const std::string& path, const Program& program) {
  // Streamed: the header as a small document, then one waypoint or event a
  // line, so no document of the whole program is ever held. The bytes are
  // layout_document(program_to_json(program))'s (the golden tests hold them).
  Program header_only;
  copy_program_robot(program, header_only);
  header_only.scene = program.scene;
  header_only.source = program.source;
  nlohmann::ordered_json header = program_to_json(header_only);
  header.erase("waypoints");
  header.erase("events");
  std::string text = internal::layout_document(header);
  text.resize(text.size() - 3);  // without its closing "\n}\n"
  AtomicFileWriter out(path);
  out.write(text);
  std::string line, element;
  const auto array = [&](const char* key, size_t n, const auto& append) {
    out.write(",\n  \"");
    out.write(key);
    out.write(n == 0 ? "\": []" : "\": [\n");
    for (size_t i = 0; i < n; ++i) {
      element.clear();
      append(element, i);
      // Through nlohmann, as program_to_json does, for the same number forms.
      line = "    " + nlohmann::ordered_json::parse(element).dump();
      line += i + 1 < n ? ",\n" : "\n";
      out.write(line);
    }
    if (n > 0)
      out.write("  ]");
  };
  array("waypoints", program.waypoints.size(),
        [&](std::string& o, size_t i) { internal::append_waypoint_json(o, program.waypoints[i], program.joint_prismatic);
        });
  array("events", program.events.size(),
        [&](std::string& o, size_t i) { internal::append_event_json(o, program.events[i]); });
  out.write("\n}\n");
  out.commit();
}

namespace {

// Reads a program through `parse`, which parses the document handing its
// array elements to the sink it is given (a file or a text).
template <typename Parse>
Program read_program_streamed(const std::string& name, Parse&& parse) {
  // Each waypoint and event becomes its compact form as soon as it is
  // parsed, so no document of the whole program is held.
  StreamedElements streamed;
  const ArrayElementSink sink = [&](const std::string& key, size_t index, const Json& element,
                                    int line) {
    if (key != "waypoints" && key != "events")
      return false;
    if (streamed.error)
      return true;  // the program is refused; the rest is only parsed
    try {
      const InputLocation at = element_location({name, line}, key, index);
      if (key == "waypoints") {
        streamed.waypoints.push_back(internal::parse_waypoint(element, at));
        streamed.waypoint_lines.push_back(line);
      } else {
        streamed.events.push_back(internal::parse_event(element, at));
      }
    } catch (const InputError& e) {
      streamed.error = e;
    }
    return true;
  };
  const Json document = parse(sink);
  return program_from_document(document, name, &streamed);
}

}  // namespace

Program internal::parse_program_text(const std::string& text, const std::string& file_name) {
  return read_program_streamed(file_name, [&](const ArrayElementSink& sink) {
    return parse_json_streaming(text, {file_name}, sink);
  });
}

Program load_program(const std::string& path) {
  return read_program_streamed(
      path, [&](const ArrayElementSink& sink) { return load_json_file_streaming(path, sink); });
}

RobotModel load_program_robot(const Program& program) {
  return internal::load_program_robot(program, {});
}

}  // namespace vdt
