// libFuzzer target: a teaching journal, recovered through the file path the
// command line uses (an in-memory file, so no disk is touched).

#include <sys/mman.h>
#include <unistd.h>

#include "fuzz_support.hpp"
#include "vdt/program/journal.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const int fd = ::memfd_create("vdt_journal_fuzz", MFD_CLOEXEC);
  if (fd < 0)
    __builtin_trap();
  if (::ftruncate(fd, 0) != 0 || ::pwrite(fd, data, size, 0) != static_cast<ssize_t>(size))
    __builtin_trap();
  static const std::string path = "/proc/self/fd/" + std::to_string(fd);
  vdt::fuzz::expect_clean_refusal([&] { (void)vdt::recover_journal(path); });
  return 0;
}
