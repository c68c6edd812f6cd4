// vdt drive-unit: an emulator of the RV-M1's drive unit on a pseudo-terminal.
// vdt send: a program sent to a drive unit (real or emulated) over a serial
// port, one command at a time, each checked with ER.

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <thread>

#include "cli_util.hpp"
#include "commands.hpp"
#include "emulator_view.hpp"
#include "vdt/core/error.hpp"
#include "vdt/core/file_rules.hpp"
#include "vdt/core/json_reader.hpp"
#include "vdt/core/units.hpp"
#include "vdt/driveunit/emulator.hpp"
#include "vdt/driveunit/rfc2217.hpp"
#include "vdt/driveunit/serial.hpp"
#include "vdt/movemaster/import.hpp"
#include "vdt/program/program_io.hpp"
#include "vdt/verify/verify.hpp"

namespace vdt::cli {

namespace {

// SIGINT / SIGTERM set this once install_stop_handler() has run; system
// calls are interrupted (no SA_RESTART).
std::atomic<bool>* g_stop_flag = nullptr;
bool stop_requested() {
  return g_stop_flag != nullptr && g_stop_flag->load();
}
void install_stop_handler() {
  g_stop_flag = &stop_on_signals();
}

struct DriveUnitArgs {
  std::string scene, log, screenshot;
  int tcp = -1;  // --tcp PORT (0: a free one; -1: the pseudo-terminal)
  double time_scale = 1.0;
  long max_steps = 100000;
  std::vector<int> inputs;
  bool gui = false, log_path = false;
};

// Wall time between two frames of the window [s]: 30 frames a second.
constexpr double kFramePeriod = 1.0 / 30.0;

// The emulator's window, drawn at most every kFramePeriod of wall time.
class LiveView {
 public:
  using Clock = std::chrono::steady_clock;
  void open(const Cell& cell) {
    view_ = std::make_unique<gui::EmulatorView>(cell, gui::EmulatorViewOptions{});
  }
  bool is_open() const { return view_ != nullptr; }
  gui::EmulatorStatus status;
  // A frame when one is due; false once the window was closed.
  bool tick() {
    if (!view_ || Clock::now() < next_)
      return true;
    next_ = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(kFramePeriod));
    return view_->draw(status);
  }
  // A last frame, written to `path` when it is not empty.
  void finish(const std::string& path) {
    if (view_)
      view_->draw(status, path);
  }

 private:
  std::unique_ptr<gui::EmulatorView> view_;
  Clock::time_point next_{};
};

// An empty scene: the arm alone on its table.
Scene empty_scene() {
  return parse_scene(nlohmann::json{{"format", "vdt-scene"},
                                    {"version", kSceneFormatVersion},
                                    {"units", {{"length", "mm"}, {"angle", "deg"}}},
                                    {"objects", nlohmann::json::array()}},
                     "(empty scene)");
}

// The unit's end of the serial line: the pseudo-terminal, or the RFC 2217
// server of --tcp (with CTS).
class UnitPort {
 public:
  virtual ~UnitPort() = default;
  /// What clients open: /dev/pts/N or rfc2217://127.0.0.1:PORT.
  virtual std::string name() const = 0;
  /// The next received line, or nothing within the timeout.
  virtual std::optional<SerialLine> read_line(double timeout_s) = 0;
  /// Sends an answer; gives up when a signal asks to stop.
  virtual void send(const std::string& answer) = 0;
  /// CTS low while the unit is busy moving (the pseudo-terminal has no modem lines).
  virtual void set_busy(bool busy) { (void)busy; }
};

class PseudoTerminalPort : public UnitPort {
 public:
  PseudoTerminalPort() : pty_(open_pseudo_terminal()), reader_(pty_.master) {}
  ~PseudoTerminalPort() override { close_pseudo_terminal(pty_); }
  std::string name() const override { return pty_.path; }
  std::optional<SerialLine> read_line(double timeout_s) override {
    return reader_.read_serial_line(timeout_s);
  }
  void send(const std::string& answer) override {
    write_all(pty_.master, answer, pty_.path, stop_requested);
  }

 private:
  PseudoTerminal pty_;
  LineReader reader_;
};

class TcpPort : public UnitPort {
 public:
  explicit TcpPort(int port) : server_(port, stop_requested) {}
  std::string name() const override { return server_.url(); }
  std::optional<SerialLine> read_line(double timeout_s) override {
    return server_.read_line(timeout_s);
  }
  void send(const std::string& answer) override { server_.send(answer); }
  void set_busy(bool busy) override { server_.set_cts(!busy); }

 private:
  Rfc2217Server server_;
};

// The log file: created or truncated, never through a symbolic link, and
// only a regular file (not a FIFO, a device or a directory) that is not an
// input of the run (--scene, by inode: core/file_rules.hpp).
int open_log(const std::string& path) {
  // What is there already: nothing, or a regular file to truncate.
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
    throw InputError({path, 0, "--log"}, "is a symbolic link; vdt writes no file through one");
  check_output_path(path);
  if (::lstat(path.c_str(), &st) == 0 && !S_ISREG(st.st_mode))
    throw InputError({path, 0, "--log"}, "is not a regular file; the log must be one");
  // O_NOFOLLOW holds if a link appears meanwhile; O_NONBLOCK never waits on a FIFO.
  const int fd =
      ::open(path.c_str(), O_WRONLY | O_CREAT | O_NOFOLLOW | O_NONBLOCK | O_CLOEXEC, 0644);
  if (fd < 0)
    throw InputError({path, 0, "--log"},
                     std::string("cannot write the log: ") + std::strerror(errno));
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) || ::ftruncate(fd, 0) != 0) {
    ::close(fd);
    throw InputError({path, 0, "--log"}, "is not a regular file; the log must be one");
  }
  return fd;
}

// Sleeps `seconds` of wall time in pieces, so that a signal ends it within 0.1 s.
void sleep_unless_stopped(double seconds) {
  constexpr double kPiece = 0.1;  // [s]
  using Clock = std::chrono::steady_clock;
  const Clock::time_point until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                     std::chrono::duration<double>(seconds));
  while (!stop_requested()) {
    const double left = std::chrono::duration<double>(until - Clock::now()).count();
    if (left <= 0)
      return;
    std::this_thread::sleep_for(std::chrono::duration<double>(std::min(left, kPiece)));
  }
}

int run_drive_unit(const DriveUnitArgs& a) {
  const Scene scene = a.scene.empty() ? empty_scene() : load_scene(a.scene);
  const RobotModel robot = load_scene_robot(scene);
  const int log = a.log.empty() ? -1 : open_log(a.log);
  // Pacing: the simulated time runs time_scale times slower than the wall
  // clock; the window (--gui) shows the motion as it goes; the port's CTS is
  // low from the first step of a motion until the command ends.
  double paced = 0;
  bool window_closed = false, busy = false;
  LiveView view;
  std::unique_ptr<UnitPort> port;
  EmulatorOptions options;
  options.max_steps = a.max_steps;
  options.inputs = a.inputs;
  options.log_path = a.log_path;
  options.on_step = [&](const Joints&, double t) {
    if (!busy && port)
      port->set_busy(busy = true);
    if (a.time_scale > 0 && t > paced)
      sleep_unless_stopped((t - paced) * a.time_scale);
    paced = std::max(paced, t);
    view.status.time_s = t;
    window_closed = window_closed || !view.tick();
  };
  Emulator emulator(robot, scene, options);
  // The window before the port: no display is an environment failure (exit 4).
  if (a.gui)
    view.open(emulator.arm().cell());
  if (a.tcp >= 0)
    port = std::make_unique<TcpPort>(a.tcp);
  else
    port = std::make_unique<PseudoTerminalPort>();
  install_stop_handler();
  print_json({{"port", port->name()}});
  std::cout.flush();
  view.status.port = port->name();
  while (!stop_requested() && !window_closed) {
    const std::optional<SerialLine> line = port->read_line(view.is_open() ? kFramePeriod : 0.2);
    if (line) {
      nlohmann::ordered_json entry;
      const std::optional<std::string> answer = emulator.handle_line(*line, &entry);
      if (busy)
        port->set_busy(busy = false);
      if (answer)
        port->send(*answer);
      if (log >= 0 && !entry.is_null())
        write_all(
            log,
            entry.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n",
            a.log);
      ++view.status.commands;
      view.status.last_command = escape_for_message(line->text);
      view.status.error = emulator.error_state();
      view.status.time_s = emulator.arm().time();
    }
    window_closed = !view.tick();
  }
  view.finish(a.screenshot);
  if (log >= 0)
    ::close(log);
  return kExitOk;
}

struct SendArgs {
  std::string program, port, scene, parity = "even", flow = "rtscts", eol = "cr";
  int baud = 9600, data_bits = 7, stop_bits = 2, from = 0;
  double timeout_s = 60;
  bool dry_run = false, no_verify = false;
};

// The lines to send: each line with a command, trimmed, with its file line.
std::vector<std::pair<int, std::string>> lines_to_send(const std::string& path) {
  const std::string text = read_text_file(path);
  std::vector<std::pair<int, std::string>> out;
  for (const UnitCommand& c : parse_movemaster(text, path)) {
    std::string line = c.label ? std::to_string(c.label) + " " + c.text : c.text;
    if (c.label && c.name.empty())
      line = std::to_string(c.label) + " '";
    out.push_back({c.file_line, line});
  }
  return out;
}

// The scene a program is verified in before it is sent: --scene, else the
// one its export's PROGRAM.meta.json embeds. With neither there is nothing
// to check against, an InputError (exit 2): --no-verify sends it unchecked.
Scene scene_to_verify_in(const SendArgs& a) {
  if (!a.scene.empty())
    return load_scene(a.scene);
  const std::string meta_path = a.program + ".meta.json";
  std::error_code ec;
  if (!std::filesystem::exists(meta_path, ec))
    throw InputError({"", 0, "--scene"}, "no scene to verify " + a.program +
                                             " in: give --scene, or keep its export's " +
                                             meta_path +
                                             " beside it (--no-verify sends it unverified)");
  const Json meta = load_json_file(meta_path, kMaxTextFileBytes);
  const JsonReader r(meta, {meta_path});
  if (!r.has("scene") || !r.raw("scene").is_object())
    r.fail("scene",
           "names no scene to verify " + a.program +
               " in (an export of a program without one, "
               "or one older than version 3): give --scene, or --no-verify to send it unverified");
  return parse_scene(r.raw("scene"), meta_path + " (scene)");
}

// Verifies the program as `vdt verify` would; false (with the reason on
// stderr) when it fails.
bool verify_before_sending(const SendArgs& a) {
  const Scene scene = scene_to_verify_in(a);
  ImportOptions io;
  io.source = "vdt send " + a.program;
  const Program program = import_movemaster_file(a.program, io);
  const RobotModel robot = load_program_robot(program);
  const VerifyReport report = verify_program(program, scene, robot, VerifyOptions{});
  if (report.ok())
    return true;
  std::cerr << "error: " << a.program << " fails verification (vdt verify for the report); "
            << "--no-verify sends it anyway\n";
  return false;
}

bool reads_answer(const std::string& line) {
  for (const char* r : {"WH", "PR", "LR", "CR", "DR", "ER"})
    if (line.rfind(r, 0) == 0)
      return true;
  return false;
}

int run_send(const SendArgs& a) {
  const auto lines = lines_to_send(a.program);
  const std::string eol = a.eol == "lf" ? "\n" : a.eol == "crlf" ? "\r\n" : "\r";
  if (!a.no_verify && !verify_before_sending(a))
    return kExitFailed;
  if (a.dry_run) {
    for (const auto& [file_line, line] : lines)
      if (file_line >= a.from)
        std::cout << line << "\n";
    return kExitOk;
  }
  SerialSettings s;
  s.baud = a.baud;
  s.data_bits = a.data_bits;
  s.parity = a.parity == "odd" ? 'O' : a.parity == "none" ? 'N' : 'E';
  s.stop_bits = a.stop_bits;
  s.flow = a.flow;
  // A serial device, or a unit behind rfc2217://HOST:PORT.
  Rfc2217Client telnet;
  ByteDecoder decode;
  int fd = -1;
  if (is_rfc2217_url(a.port)) {
    telnet = connect_rfc2217(a.port, s);
    fd = telnet.fd;
    decode = [&telnet](std::string_view raw, std::string& data) {
      telnet.endpoint->decode(raw, data);
    };
  } else {
    fd = open_serial(a.port, s);
  }
  const auto send_line = [&](const std::string& text) {
    write_all(fd, telnet.endpoint ? Rfc2217Endpoint::escape(text + eol) : text + eol, a.port);
  };
  install_stop_handler();
  LineReader reader(fd, decode);
  size_t sent = 0, total = 0;
  for (const auto& l : lines)
    total += l.first >= a.from ? 1 : 0;
  for (const auto& [file_line, line] : lines) {
    if (file_line < a.from)
      continue;
    if (stop_requested()) {
      std::cerr << "stopped by a signal before line " << file_line << "\n";
      ::close(fd);
      return 130;
    }
    // The command, its answer when it reads one, then ER: the unit answers
    // only once it has finished the command.
    // A reading command's answer may be an empty line (PR of an undefined
    // position); ER's never is, so an empty line before it is skipped.
    send_line(line);
    if (reads_answer(line)) {
      const auto answer = reader.read_line(a.timeout_s);
      std::cout << (answer ? *answer : std::string()) << "\n";
    }
    send_line("ER");
    auto er = reader.read_nonempty_line(a.timeout_s);
    // Ctrl-C while waiting: finish the current command first.
    if (!er && stop_requested())
      er = reader.read_nonempty_line(a.timeout_s);
    ++sent;
    if (!er || *er != "0") {
      std::cerr << a.program << ":" << file_line << ": " << line << ": "
                << (er ? "the unit answers error " + *er : "no answer within the timeout") << "\n";
      ::close(fd);
      return kExitFailed;
    }
    std::cerr << "sent " << sent << "/" << total << " (line " << file_line << "): " << line << "\n";
  }
  ::close(fd);
  return kExitOk;
}

// vdt drive-unit: the emulated unit.
void add_drive_unit_command(CLI::App& app) {
  auto d = std::make_shared<DriveUnitArgs>();
  CLI::App* du = app.add_subcommand(
      "drive-unit",
      "Emulate the RV-M1's drive unit on a pseudo-terminal (or, with --tcp, an RFC 2217\n"
      "port on 127.0.0.1). Prints {\"port\": \"/dev/pts/N\"} ({\"port\": \"rfc2217://...\"})\n"
      "as its first line, then runs each received line (CR, LF or CR LF ends it; an empty\n"
      "line is ignored; a line of over 1024 bytes or with a non-ASCII byte is error mode) on the\n"
      "simulated arm in the scene at the SP speeds, keeps the 629 positions and the stored\n"
      "program, and answers WH, PR, LR, CR, DR and ER in the unit's form ending in CR LF.\n"
      "An illegal command, an unreachable position or a collision is error mode (ER answers\n"
      "2, motion is ignored until RS). Serves until SIGINT / SIGTERM. With a scene, GC grasps\n"
      "a part and GO releases it as vdt verify replays them (sim). docs/movemaster.md.");
  du->add_option("--scene", d->scene, "Scene file (default: an empty scene)");
  du->add_option("--tcp", d->tcp,
                 "Serve the unit over TCP on 127.0.0.1:PORT (0: a free port) as an RFC 2217\n"
                 "port instead of a pseudo-terminal; the first line is then\n"
                 "{\"port\": \"rfc2217://127.0.0.1:PORT\"}, and CTS is low while the unit moves")
      ->check(CLI::Range(0, 65535));
  du->add_option("--log", d->log, "Write one JSON line per received command to this file");
  du->add_flag("--log-path", d->log_path,
               "With --log: each record also has \"path\", every configuration the command\n"
               "stepped through (time, TCP pose, the held part's placement)");
  du->add_option("--time-scale", d->time_scale, "Wall seconds per simulated second (0: instant)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  du->add_option("--max-steps", d->max_steps, "Stored-program lines one RN may run")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  du->add_option("--inputs", d->inputs, "Values of the input port read by ID / IN in turn")
      ->delimiter(',');
  du->add_flag("--gui", d->gui,
               "Show the emulated arm live in a window (the teaching window's renderer); no\n"
               "display is exit 4. Closing the window stops the emulator");
  du->add_option("--screenshot", d->screenshot,
                 "With --gui: write the window's last frame to this PNG when the emulator stops");
  set_action(du, [d]() {
    if (!d->screenshot.empty() && !d->gui)
      throw InputError({"", 0, "--screenshot"}, "--screenshot needs --gui");
    if (d->log_path && d->log.empty())
      throw InputError({"", 0, "--log-path"}, "--log-path needs --log");
    return run_drive_unit(*d);
  });
}

// vdt send: a program to a real (or emulated) unit.
void add_send_command(CLI::App& app) {
  auto s = std::make_shared<SendArgs>();
  CLI::App* se = app.add_subcommand(
      "send",
      "Send a drive-unit program over a serial port, one command a line, each followed by ER;\n"
      "waits for the answer (the unit answers once it has finished the command) and stops at\n"
      "the first non-zero answer, reporting the line on stderr (exit 1). Verifies the program\n"
      "first, before anything is sent, in the scene of --scene or else the one its export's\n"
      "PROGRAM.meta.json embeds (neither: exit 2); exit 1 when it fails, unless --no-verify.\n"
      "Progress on stderr; Ctrl-C stops after the current command (exit 130).");
  se->add_option("program", s->program, "Drive-unit program text")->required();
  se->add_option("--port", s->port,
                 "Serial device, e.g. /dev/ttyUSB0, or an RFC 2217 port rfc2217://HOST:PORT");
  se->add_option("--scene", s->scene,
                 "Scene to verify in (default: the one PROGRAM.meta.json embeds)");
  se->add_option("--baud", s->baud, "Baud rate")->capture_default_str();
  se->add_option("--data-bits", s->data_bits, "Data bits")
      ->check(CLI::Range(5, 8))
      ->capture_default_str();
  se->add_option("--parity", s->parity, "even, odd or none")
      ->check(CLI::IsMember({"even", "odd", "none"}))
      ->capture_default_str();
  se->add_option("--stop-bits", s->stop_bits, "1 or 2")
      ->check(CLI::IsMember({1, 2}))
      ->capture_default_str();
  se->add_option("--flow", s->flow, "rtscts, xonxoff or none")
      ->check(CLI::IsMember({"rtscts", "xonxoff", "none"}))
      ->capture_default_str();
  se->add_option("--eol", s->eol, "Line ending sent: cr, lf or crlf")
      ->check(CLI::IsMember({"cr", "lf", "crlf"}))
      ->capture_default_str();
  se->add_option("--timeout", s->timeout_s, "Seconds to wait for each answer")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  se->add_option("--from", s->from, "Start at this line of the file (resume)")
      ->check(CLI::PositiveNumber);
  se->add_flag("--dry-run", s->dry_run, "Print the lines it would send and stop");
  se->add_flag("--no-verify", s->no_verify, "Send without verifying first");
  set_action(se, [s]() {
    if (!s->dry_run && s->port.empty())
      throw InputError({"", 0, "--port"}, "a serial port is required (or --dry-run)");
    return run_send(*s);
  });
}

}  // namespace

void add_driveunit_commands(CLI::App& app) {
  add_drive_unit_command(app);
  add_send_command(app);
}

}  // namespace vdt::cli
