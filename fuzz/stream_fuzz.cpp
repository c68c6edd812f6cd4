// Fuzzes the vdt-hand-stream message parser and the stream's drop rules
// (hand/stream.hpp): any bytes are a sample, a header or a counted drop, never
// a crash or an exception.

#include "fuzz_support.hpp"
#include "vdt/hand/stream.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = vdt::fuzz::as_text(data, size);
  vdt::hand::StreamGate gate("0123456789abcdef0123456789abcdef");
  // The message alone, then twice through the gate (the second a duplicate or late).
  (void)vdt::hand::parse_stream_message(text);
  (void)gate.accept(text);
  (void)gate.accept(text);
  if (gate.received() != 2)
    __builtin_trap();
  return 0;
}
