#pragma once
/// \file
/// The C/F splitting Ω = C ∪ F of a level (Section 3.4): values of a splitting vector.

#include <cstdint>
#include <vector>

namespace sphaml::aml {

/// One byte per point: fine_point, coarse_point (undecided only during a splitting).
using cf_splitting = std::vector<std::int8_t>;
/// An F point: its value is interpolated from C points.
inline constexpr std::int8_t fine_point = 0;
/// A C point: it is also a point of the next coarser level.
inline constexpr std::int8_t coarse_point = 1;
/// Neither yet, while a splitting runs.
inline constexpr std::int8_t undecided_point = -1;

/// Number of C points.
inline std::int64_t count_coarse(const cf_splitting& cf)
{
    std::int64_t c = 0;
    for (auto t : cf) c += (t == coarse_point);
    return c;
}

} // namespace sphaml::aml
