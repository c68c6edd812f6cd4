#pragma once
/// Shared inside vdt::hand: the trace's "keys" field, read by the trace
/// parser and by the browser's landmark messages with the same rules.

#include "vdt/core/json_reader.hpp"
#include "vdt/hand/trace.hpp"

namespace vdt::hand::internal {

/// Reads the optional "keys" array of `object` (each of "grip_close",
/// "grip_open" at most once) into out.grip_close / out.grip_open. Throws
/// InputError naming the element.
void read_trace_keys(const JsonReader& object, HandSample& out);

}  // namespace vdt::hand::internal
