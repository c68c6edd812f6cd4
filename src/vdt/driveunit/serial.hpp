#pragma once
/// Serial lines for the drive unit: a pseudo-terminal the emulator serves,
/// a real serial port opened with termios, and reading answer lines with a
/// timeout. POSIX only.

#include <optional>
#include <string>

namespace vdt {

/// A pseudo-terminal: the emulator reads and writes `master`; clients open
/// `path`. The emulator keeps a descriptor of the client side open itself, so
/// that clients may open and close the port without the master seeing a hang-up.
struct PseudoTerminal {
  int master = -1;
  int held_slave = -1;
  std::string path;  ///< e.g. "/dev/pts/3"
};

/// Opens a pseudo-terminal (posix_openpt) in raw mode. Throws InputError on failure.
PseudoTerminal open_pseudo_terminal();

/// Closes both descriptors.
void close_pseudo_terminal(PseudoTerminal& pty);

/// Serial settings of the RV-M1's RS-232C port (shared/reference/rv-m1.md:
/// 9600 baud, 7 data bits, even parity, 2 stop bits, hardware handshake).
struct SerialSettings {
  int baud = 9600;
  int data_bits = 7;            ///< 5..8
  char parity = 'E';            ///< 'E', 'O' or 'N'
  int stop_bits = 2;            ///< 1 or 2
  std::string flow = "rtscts";  ///< "rtscts", "xonxoff" or "none"
};

/// Opens `path` read-write, raw, with the settings. Throws InputError naming
/// the path and what failed (an unsupported baud rate, a device that is not a
/// terminal). A pseudo-terminal (/dev/pts/N), which refuses 7 data bits and
/// parity, is opened with the rest of the settings.
int open_serial(const std::string& path, const SerialSettings& settings);

/// Reads lines ended by CR, LF or CR LF from a descriptor.
class LineReader {
 public:
  explicit LineReader(int fd) : fd_(fd) {}
  /// The next line without its ending, or nullopt when `timeout_s` passes
  /// first (or the other side is gone). A negative timeout waits forever.
  std::optional<std::string> read_line(double timeout_s);

 private:
  int fd_;
  std::string buffer_;
  bool skip_lf_ = false;  ///< the last line ended in CR: drop a following LF
};

/// Writes all of `text`; throws InputError naming `what` on failure.
void write_all(int fd, const std::string& text, const std::string& what);

}  // namespace vdt
