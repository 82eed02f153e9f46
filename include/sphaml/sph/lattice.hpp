#pragma once
/// \file
/// The uniform lattice of (Np+1)^d particles on [0,1]^d (Table 2) with its fixed sensors.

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
    /// sensors (Definition 2): 8 gives the paper's 7×7 = 49 sensors (7³ = 343 in 3D).
    std::int64_t sensor_np = 8;
};

/// Largest Np whose (Np+1)^Dim particles still fit in Index.
template <class Index, int Dim = 2>
constexpr std::int64_t max_lattice_np()
{
    // Largest s with s^Dim ≤ limit (binary search, no overflow for 64-bit Index), then np = s − 1.
    constexpr auto limit = static_cast<std::uint64_t>(std::numeric_limits<Index>::max());
    auto fits = [](std::uint64_t s) { // limit: a constant, used without capture
        std::uint64_t v = 1;
        for (int a = 0; a < Dim; ++a) {
            if (v > limit / s) return false;
            v *= s;
        }
        return true;
    };
    std::uint64_t lo = 1, hi = std::uint64_t(1) << (Dim == 2 ? 32 : 22);
    while (lo + 1 < hi) {
        const std::uint64_t mid = lo + (hi - lo) / 2;
        (fits(mid) ? lo : hi) = mid;
    }
    return static_cast<std::int64_t>(lo) - 1;
}

/// Layers first_layer … last_layer of the uniform lattice along its last axis (rows y_j in
/// 2D, planes z_k in 3D), with the coordinates, flags and storage order of those particles in
/// make_uniform_lattice(np): particle p here is particle p + first_layer·(Np+1)^(Dim−1)
/// there. A rank's slab of a decomposed lattice, built without the rest of it.
/// \throws invalid_parameter when Np < 2, Np too large for Index, sensor_np < 2, or the
/// layers are not 0 ≤ first_layer ≤ last_layer ≤ Np
template <class Scalar = double, int Dim = 2, class Index = std::int32_t>
particle_set<Scalar, Dim> make_lattice_layers(std::int64_t np, std::int64_t first_layer, std::int64_t last_layer,
                                              lattice_params prm = {})
{
    using set_type = particle_set<Scalar, Dim>;
    const std::string power = Dim == 2 ? "^2" : "^3";
    if (np < 2)
        throw invalid_parameter("uniform lattice: np = " + std::to_string(np) + ", expected np >= 2");
    constexpr std::int64_t np_max = max_lattice_np<Index, Dim>();
    if (np > np_max)
        throw invalid_parameter("uniform lattice: np = " + std::to_string(np) + " gives (np+1)" + power +
                                " particles, more than the index type holds; expected np <= " + std::to_string(np_max));
    if (prm.sensor_np < 2)
        throw invalid_parameter("uniform lattice: sensor_np = " + std::to_string(prm.sensor_np) + ", expected >= 2");
    if (!(0 <= first_layer && first_layer <= last_layer && last_layer <= np))
        throw invalid_parameter("uniform lattice: layers " + std::to_string(first_layer) + " to " +
                                std::to_string(last_layer) + ", expected 0 <= first <= last <= np = " +
                                std::to_string(np));

    const std::int64_t side = np + 1;
    const std::int64_t layers = last_layer - first_layer + 1;
    const std::int64_t per_layer = Dim == 3 ? side * side : side;
    const auto n = static_cast<std::size_t>(per_layer * layers);
    typename set_type::coordinates_type c;
    for (auto& v : c) v.resize(n);
    std::vector<std::uint8_t> flags(n);
    const Scalar np_s = static_cast<Scalar>(np);
    auto on_side = [np](std::int64_t i) { return i == 0 || i == np; };
    auto at_sensor = [&](std::int64_t i) { return !on_side(i) && (i * prm.sensor_np) % np == 0; };
    // In 2D the layers are rows j (one plane k = 0); in 3D they are planes k with every row.
    const std::int64_t k_first = Dim == 3 ? first_layer : 0, k_last = Dim == 3 ? last_layer : 0;
    const std::int64_t j_first = Dim == 3 ? 0 : first_layer, j_last = Dim == 3 ? np : last_layer;
    std::size_t p = 0;
    for (std::int64_t k = k_first; k <= k_last; ++k) {
        const bool k_boundary = Dim == 3 && on_side(k);
        const bool k_sensor = Dim == 2 || at_sensor(k);
        for (std::int64_t j = j_first; j <= j_last; ++j) {
            // i/Np is correctly rounded, so a sensor's coordinate a/sensor_np is bit-identical at every Np.
            const Scalar yj = static_cast<Scalar>(j) / np_s;
            const bool j_boundary = k_boundary || on_side(j);
            const bool j_sensor = k_sensor && at_sensor(j);
            for (std::int64_t i = 0; i < side; ++i, ++p) {
                c[0][p] = static_cast<Scalar>(i) / np_s;
                c[1][p] = yj;
                if constexpr (Dim == 3) c[2][p] = static_cast<Scalar>(k) / np_s;
                const bool boundary = j_boundary || on_side(i);
                const bool sensor = !boundary && j_sensor && at_sensor(i);
                flags[p] = static_cast<std::uint8_t>((boundary ? set_type::boundary_bit : 0) |
                                                     (sensor ? set_type::sensor_bit : 0));
            }
        }
    }
    return set_type::lattice(std::move(c), std::move(flags), Scalar(1) / np_s, np);
}

/// The uniform lattice x_i = i/Np, y_j = j/Np (, z_k = k/Np), i, j, k = 0..Np, in
/// lexicographic order (x fastest), Δx = 1/Np. Particles on the sides (faces in 3D) are
/// boundary particles. A particle is a sensor when its coordinates are those of an interior
/// particle of the sensor_np lattice, which happens at every Np that is a multiple of sensor_np.
/// \tparam Dim  2 (the paper's unit square, the default) or 3 (the unit cube)
/// \throws invalid_parameter when Np < 2, Np too large for Index, or sensor_np < 2
template <class Scalar = double, int Dim = 2, class Index = std::int32_t>
particle_set<Scalar, Dim> make_uniform_lattice(std::int64_t np, lattice_params prm = {})
{
    return make_lattice_layers<Scalar, Dim, Index>(np, 0, np, prm);
}

} // namespace sphaml::sph
