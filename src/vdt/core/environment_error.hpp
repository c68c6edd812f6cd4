#pragma once
/// The error for a machine that lacks what a command needs.

#include <stdexcept>

namespace vdt {

/// Thrown when the machine lacks what a command needs (no EGL or GL
/// display, no OpenGL 3.3): not the input's fault. The message says what is
/// missing. The CLI exits 4 for it.
class EnvironmentError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace vdt
