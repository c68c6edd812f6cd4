#pragma once
/// Content hashes for identifying files (a program records the hash of the
/// robot description it was taught with).

#include <cstdint>
#include <string>
#include <string_view>

namespace vdt {

/// 64-bit FNV-1a of the bytes of `data`.
std::uint64_t fnv1a64(std::string_view data);

/// fnv1a64 as 16 lower-case hex digits, prefixed "fnv1a64:".
std::string content_hash(std::string_view data);

}  // namespace vdt
