#pragma once
/// Unit conversions at the boundaries. Inside the library everything is SI
/// (metres, radians, seconds); millimetres and degrees appear only in files,
/// on the command line and in the GUI.

#include <numbers>

namespace vdt {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kMmPerM = 1000.0;

/// millimetres -> metres
constexpr double mm_to_m(double mm) {
  return mm / kMmPerM;
}
/// metres -> millimetres
constexpr double m_to_mm(double m) {
  return m * kMmPerM;
}
/// degrees -> radians
constexpr double deg_to_rad(double deg) {
  return deg * kPi / 180.0;
}
/// radians -> degrees
constexpr double rad_to_deg(double rad) {
  return rad * 180.0 / kPi;
}

/// Wraps an angle [rad] into (-pi, pi].
double wrap_angle(double angle);

}  // namespace vdt
