// pi and the degree, in double: one definition for every layer (M_PI is POSIX, not C++17).
#pragma once

namespace iaofc::core {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;  // radians per degree

}  // namespace iaofc::core
