#pragma once
// The units the configuration and the outputs use, in SI: a value in those
// units times its constant is SI, an SI value divided by it is in them. The
// computation itself is SI throughout.
namespace heart::units
{
constexpr double kpa = 1e3;      ///< Pa
constexpr double mm = 1e-3;      ///< m
constexpr double ml = 1e-6;      ///< m^3
constexpr double mm3 = mm * mm * mm; ///< m^3
constexpr double mmhg = 133.322; ///< Pa
constexpr double ms = 1e-3;      ///< s
} // namespace heart::units
