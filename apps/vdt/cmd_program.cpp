// vdt export / vdt import / vdt refine: taught programs to and from the drive
// unit's language, and their refinement.

#include <iostream>
#include <memory>
#include <optional>

#include "cli_util.hpp"
#include "commands.hpp"
#include "vdt/core/atomic_file.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/movemaster/export.hpp"
#include "vdt/movemaster/import.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/program/refine.hpp"
#include "vdt/workflow/pipeline.hpp"

namespace vdt::cli {

namespace {

struct ExportArgs {
  std::string program, output, format = "movemaster";
  int speed = 5;
  bool crlf = false, stored = false;
  double grip_dwell_s = 0.5;
};

struct ImportArgs {
  std::string input, output, scene, robot = "rv-m1";
  double tool_length_mm = -1;
  long max_steps = 100000;
  std::vector<int> inputs;
};

struct RefineArgs {
  std::string program, output;
  double tolerance_mm = 1, tolerance_deg = 1;
};

// Runs `body`, giving library errors that name no file the file `path`.
template <typename F>
auto in_file(const std::string& path, F&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    if (!e.where().file.empty())
      throw;
    throw InputError({path, e.where().line, e.where().field}, e.reason());
  }
}

// Reads a scene file as JSON; it must be an object with "format": "vdt-scene".
nlohmann::json load_scene(const std::string& path) {
  Json scene = load_json_file(path);
  if (!scene.is_object())
    throw InputError({path}, "expected a scene object");
  const auto it = scene.find("format");
  if (it == scene.end() || *it != "vdt-scene")
    throw InputError({path, 0, "format"},
                     "expected \"vdt-scene\", got " +
                         (it == scene.end() ? std::string("nothing") : describe_json(*it)));
  return scene;
}

void add_export_command(CLI::App& app) {
  // vdt export PROGRAM --format F -o OUT
  auto ex = std::make_shared<ExportArgs>();
  CLI::App* exp = app.add_subcommand(
      "export",
      "Export a program for the drive unit or other tools.\n"
      "movemaster: NT, TL [mm], one PD n, x, y, z [mm], pitch, roll [deg] (0.1 resolution)\n"
      "per distinct pose, SP, OG (the origin, all joints 0), then MO n / MS n, k (straight\n"
      "moves; k = one point per 10 mm, 1..99) with ,O / ,C for the hand, GC / GO at the\n"
      "gripper events each followed by TI (--grip-dwell); no motion to the pose the arm is\n"
      "at. --stored numbers the lines from SP on (10, 20, ...) ending in ED, then RN.\n"
      "Metadata in OUT.meta.json. At most 629 positions. docs/movemaster.md.\n"
      "Lines end in LF unless --crlf (vdt send ends them as the unit wants).\n"
      "csv: one row per waypoint (mm, deg, s). json: waypoints and events (mm, deg, s).\n"
      "Any other arm (a program taught on a URDF): csv is t_s,<joint names>, one row a\n"
      "waypoint, timed at the arm's joint speeds at --speed; json the same with events;\n"
      "urscript (6 revolute joints) one movej / movel a waypoint at its taught speed and\n"
      "the gripper as hook functions (docs/robots.md). movemaster is the RV-M1's only.\n"
      "Exits 2 on bad input, 3 when a rounded pose is out of reach.");
  exp->add_option("program", ex->program, "Program file (vdt-program JSON)")->required();
  exp->add_option("--format", ex->format, "movemaster, csv, json or urscript")
      ->check(CLI::IsMember({"movemaster", "csv", "json", "urscript"}))
      ->capture_default_str();
  exp->add_option("-o,--output", ex->output, "Output file")->required();
  exp->add_option("--speed", ex->speed,
                  "movemaster: SP speed 0..9 (9 fastest); any arm's csv / json: the same "
                  "fraction (n + 1) / 10 of its joint speeds")
      ->check(CLI::Range(0, 9))
      ->capture_default_str();
  exp->add_flag("--crlf", ex->crlf, "movemaster: end lines with CR LF instead of LF");
  exp->add_option("--grip-dwell", ex->grip_dwell_s,
                  "movemaster: TI after each GC / GO [s], 0.1 s steps (0: none)")
      ->check(CLI::Range(0.0, 3276.7))
      ->capture_default_str();
  exp->add_flag("--stored", ex->stored,
                "movemaster: a line-numbered program for the unit's memory (PD in direct mode "
                "first, ED, then RN)");
  set_action(exp, [ex]() {
    const Program program = load_program(ex->program);
    const RobotModel model = in_file(ex->program, [&] { return load_program_robot(program); });
    ExportOptions options;
    options.format = parse_export_format(ex->format);
    options.speed = ex->speed;
    options.crlf = ex->crlf;
    options.grip_dwell = ex->grip_dwell_s;
    options.stored = ex->stored;
    const ExportResult res =
        in_file(ex->program, [&] { return export_program(program, model, options); });
    if (!res.ok()) {
      std::cerr << "error: " << ex->program << ": " << res.failure << "\n";
      return kExitUnreachable;
    }
    // The program and its metadata change together or not at all.
    workflow::write_export(ex->output, res);
    nlohmann::ordered_json report = {{"output", ex->output},
                                     {"format", ex->format},
                                     {"points", program.waypoints.size()},
                                     {"events", program.events.size()}};
    if (!res.meta.empty())
      report["meta"] = ex->output + ".meta.json";
    print_json(report);
    return kExitOk;
  });
}

void add_import_command(CLI::App& app) {
  // vdt import PROG.txt -o PROGRAM.json
  auto im = std::make_shared<ImportArgs>();
  CLI::App* imp = app.add_subcommand(
      "import",
      "Import a drive-unit program (the RV-M1's command language, docs/movemaster.md: one\n"
      "command per line, upper case, numbers rounded to 0.1; stored programs with line numbers\n"
      "and ' comments run as the unit runs them) by simulating the unit; each motion becomes\n"
      "a waypoint, GC / GO gripper events. Writes a vdt-program; output-port changes go to\n"
      "stderr. Exits 2 naming the line on an unknown command, a malformed line, an undefined\n"
      "position, a pose out of reach, or a loop that runs past --max-steps.");
  imp->add_option("input", im->input, "Drive-unit program text")->required();
  imp->add_option("-o,--output", im->output, "Program file to write (vdt-program JSON)")
      ->required();
  imp->add_option("--scene", im->scene, "Scene file (vdt-scene JSON) to embed");
  imp->add_option("--tool-length", im->tool_length_mm,
                  "Tool length [mm] until the file's first TL (default: the robot description's)")
      ->check(CLI::PositiveNumber);
  imp->add_option("--robot", im->robot, "Robot description: a name or a path")
      ->capture_default_str();
  imp->add_option("--max-steps", im->max_steps,
                  "Stored-program lines one RN may run before the import stops (exit 2)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  imp->add_option("--inputs", im->inputs,
                  "Values of the input port read by ID / IN in turn (the last repeats), e.g. "
                  "--inputs 0,1,3")
      ->delimiter(',');
  set_action(imp, [im]() {
    ImportOptions options;
    options.robot = im->robot;
    options.tool_length = im->tool_length_mm > 0 ? mm_to_m(im->tool_length_mm) : -1;
    if (!im->scene.empty())
      options.scene = load_scene(im->scene);
    options.source = "vdt import " + im->input;
    options.max_steps = im->max_steps;
    options.inputs = im->inputs;
    std::vector<std::string> log;
    options.log = &log;
    const Program program = import_movemaster_file(im->input, options);
    for (const std::string& line : log)
      std::cerr << im->input << ": " << line << "\n";
    save_program(im->output, program);
    print_json({{"output", im->output},
                {"points", program.waypoints.size()},
                {"events", program.events.size()}});
    return kExitOk;
  });
}

void add_refine_command(CLI::App& app) {
  // vdt refine PROGRAM -o OUT
  auto rf = std::make_shared<RefineArgs>();
  CLI::App* ref = app.add_subcommand(
      "refine",
      "Remove waypoints the path does not need (Ramer-Douglas-Peucker over TCP position and\n"
      "orientation); gripper events, changes of held object or motion, the first and the\n"
      "last are kept, and so is a point whose shortcut, replayed in the program's scene,\n"
      "would collide or leave the joint ranges.\n"
      "Prints {\"points_before\", \"points_after\", \"max_deviation_mm\", \"max_deviation_deg\"}.");
  ref->add_option("program", rf->program, "Program file (vdt-program JSON)")->required();
  ref->add_option("-o,--output", rf->output, "Refined program file to write")->required();
  ref->add_option("--tolerance-mm", rf->tolerance_mm, "Largest TCP deviation from the path [mm]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  ref->add_option("--tolerance-deg", rf->tolerance_deg,
                  "Largest orientation deviation from the path [deg]")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  set_action(ref, [rf]() {
    const Program program = load_program(rf->program);
    const RobotModel model = in_file(rf->program, [&] { return load_program_robot(program); });
    RefineOptions options;
    options.tolerance_m = mm_to_m(rf->tolerance_mm);
    options.tolerance_rad = deg_to_rad(rf->tolerance_deg);
    // Shortcuts are replayed against the program's scene (collisions and
    // ranges); a program without a scene gets the joint-range check only.
    std::optional<Scene> scene;
    if (program.scene.is_object())
      scene = parse_scene(program.scene, rf->program + " (embedded scene)");
    std::string warning;
    const ShortcutCheck check =
        workflow::shortcut_check_for(program, scene ? &*scene : nullptr, model, &warning);
    if (!warning.empty())
      std::cerr << "warning: " << rf->program << ": " << warning << "\n";
    RefineResult res = refine_program(program, options, check);
    res.program.source += "; vdt refine --tolerance-mm " + nlohmann::json(rf->tolerance_mm).dump() +
                          " --tolerance-deg " + nlohmann::json(rf->tolerance_deg).dump();
    save_program(rf->output, res.program);
    print_json({{"points_before", res.points_before},
                {"points_after", res.points_after},
                {"max_deviation_mm", tidy(m_to_mm(res.max_deviation_m))},
                {"max_deviation_deg", tidy(rad_to_deg(res.max_deviation_rad))}});
    return kExitOk;
  });
}

}  // namespace

void add_program_commands(CLI::App& app) {
  add_export_command(app);
  add_import_command(app);
  add_refine_command(app);
}

}  // namespace vdt::cli
