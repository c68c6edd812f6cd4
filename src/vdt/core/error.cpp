#include "vdt/core/error.hpp"

namespace vdt {

std::string InputLocation::to_string() const {
  std::string out = file;
  if (line > 0) {
    out.append(out.empty() ? "line " : ":");
    out.append(std::to_string(line));
  }
  if (!field.empty()) {
    if (!out.empty())
      out.append(": ");
    out.append(field);
  }
  return out;
}

namespace {

// Length of the valid UTF-8 sequence starting at text[i] (2..4), or 0.
size_t utf8_sequence_length(std::string_view text, size_t i) {
  const auto byte = [&](size_t k) { return static_cast<unsigned char>(text[k]); };
  const unsigned char c = byte(i);
  size_t n = 0;
  unsigned char lo = 0x80, hi = 0xbf;  // bounds of the second byte
  if (c >= 0xc2 && c <= 0xdf) {
    n = 2;
  } else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    lo = c == 0xe0 ? 0xa0 : 0x80;  // no overlong forms
    hi = c == 0xed ? 0x9f : 0xbf;  // no surrogates
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    lo = c == 0xf0 ? 0x90 : 0x80;
    hi = c == 0xf4 ? 0x8f : 0xbf;  // nothing past U+10FFFF
  } else {
    return 0;
  }
  if (i + n > text.size() || byte(i + 1) < lo || byte(i + 1) > hi)
    return 0;
  for (size_t k = 2; k < n; ++k)
    if (byte(i + k) < 0x80 || byte(i + k) > 0xbf)
      return 0;
  return n;
}

std::string compose(const InputLocation& where, const std::string& what) {
  std::string out = where.to_string();
  if (out.empty())
    return what;
  out.append(": ");
  out.append(what);
  return out;
}

}  // namespace

std::string escape_for_message(std::string_view text) {
  static const char* kHex = "0123456789abcdef";
  std::string out;
  out.reserve(text.size());
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out.push_back(static_cast<char>(c));
      ++i;
      continue;
    }
    if (c >= 0x80) {
      if (const size_t n = utf8_sequence_length(text, i); n > 0) {
        out.append(text.substr(i, n));
        i += n;
        continue;
      }
    }
    // A control character, DEL or a byte of invalid UTF-8.
    if (c == '\n') {
      out.append("\\n");
    } else if (c == '\t') {
      out.append("\\t");
    } else if (c == '\r') {
      out.append("\\r");
    } else {
      out.append("\\x");
      out.push_back(kHex[c >> 4]);
      out.push_back(kHex[c & 0xf]);
    }
    ++i;
  }
  return out;
}

InputError::InputError(InputLocation where, const std::string& what)
    : std::runtime_error(escape_for_message(compose(where, what))),
      where_(std::move(where)),
      reason_(escape_for_message(what)) {}

}  // namespace vdt
