#pragma once
// Shared by the libFuzzer targets: the bytes as a string, and the one
// exception a parser may throw. Anything else escaping -- another exception,
// a crash, a sanitizer report, a hang -- is a finding.

#include <cstddef>
#include <cstdint>
#include <string>

#include "vdt/core/error.hpp"

namespace vdt::fuzz {

/// The fuzzer's bytes as a string.
inline std::string as_text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

/// Runs `parse`; an InputError is the expected refusal of bad input and must
/// name where it was found (the file name given to the parser).
template <typename F>
void expect_clean_refusal(F&& parse) {
  try {
    parse();
  } catch (const InputError& e) {
    if (e.where().file.empty())
      __builtin_trap();  // a refusal that names no file
  }
}

}  // namespace vdt::fuzz
