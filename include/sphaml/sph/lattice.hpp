#pragma once
/// \file
/// The uniform lattice of (Np+1)² particles on [0,1]² (Table 2) with its fixed sensors.

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "particle_set.hpp"

namespace sphaml::sph {

/// Parameters of the uniform lattice.
struct lattice_params {
    /// Np of the coarsest main discretization whose interior particles are the fixed
    /// sensors (Definition 2): 8 gives the paper's 7×7 = 49 sensors.
    std::int64_t sensor_np = 8;
};

/// Largest Np whose (Np+1)² particles still fit in Index.
template <class Index>
constexpr std::int64_t max_lattice_np()
{
    // Largest s with s² ≤ limit (binary search, no overflow for 64-bit Index), then np = s − 1.
    const auto limit = static_cast<std::uint64_t>(std::numeric_limits<Index>::max());
    std::uint64_t lo = 1, hi = std::uint64_t(1) << 32;
    while (lo + 1 < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        (mid <= limit / mid ? lo : hi) = mid;
    }
    return static_cast<std::int64_t>(lo) - 1;
}

/// The uniform lattice x_i = i/Np, y_j = j/Np, i, j = 0..Np, in lexicographic order
/// (x fastest), Δx = 1/Np. Particles on the four sides are boundary particles.
/// A particle is a sensor when its coordinates are those of an interior particle of the
/// sensor_np lattice, which happens at every Np that is a multiple of sensor_np.
/// \throws invalid_parameter when Np < 2, Np too large for Index, or sensor_np < 2
template <class Scalar = double, class Index = std::int32_t>
particle_set<Scalar> make_uniform_lattice(std::int64_t np, lattice_params prm = {})
{
    if (np < 2)
        throw invalid_parameter("uniform lattice: np = " + std::to_string(np) + ", expected np >= 2");
    constexpr std::int64_t np_max = max_lattice_np<Index>();
    if (np > np_max)
        throw invalid_parameter("uniform lattice: np = " + std::to_string(np) + " gives (np+1)^2 particles, more than the index type holds; expected np <= " +
                                std::to_string(np_max));
    if (prm.sensor_np < 2)
        throw invalid_parameter("uniform lattice: sensor_np = " + std::to_string(prm.sensor_np) + ", expected >= 2");

    const std::int64_t side = np + 1;
    const auto n = static_cast<std::size_t>(side * side);
    std::vector<Scalar> x(n), y(n);
    std::vector<std::uint8_t> flags(n);
    const Scalar np_s = static_cast<Scalar>(np);
    for (std::int64_t j = 0; j < side; ++j) {
        // i/Np is correctly rounded, so a sensor's coordinate a/sensor_np is bit-identical at every Np.
        const Scalar yj = static_cast<Scalar>(j) / np_s;
        const bool j_boundary = (j == 0 || j == np);
        const bool j_sensor = !j_boundary && (j * prm.sensor_np) % np == 0;
        for (std::int64_t i = 0; i < side; ++i) {
            const auto p = static_cast<std::size_t>(j * side + i);
            x[p] = static_cast<Scalar>(i) / np_s;
            y[p] = yj;
            const bool boundary = j_boundary || i == 0 || i == np;
            const bool sensor = !boundary && j_sensor && (i * prm.sensor_np) % np == 0;
            flags[p] = static_cast<std::uint8_t>((boundary ? particle_set<Scalar>::boundary_bit : 0) |
                                                 (sensor ? particle_set<Scalar>::sensor_bit : 0));
        }
    }
    return particle_set<Scalar>::lattice(std::move(x), std::move(y), std::move(flags), Scalar(1) / np_s, np);
}

} // namespace sphaml::sph
