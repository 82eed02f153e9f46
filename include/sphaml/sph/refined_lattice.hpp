#pragma once
/// \file
/// A lattice of the unit box with a refined region: particles of two resolutions meeting at a
/// ratio:1 interface, each carrying its own volume and smoothing length.

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "canonical_disorder.hpp"
#include "particle_set.hpp"

namespace sphaml::sph {

/// Parameters of make_refined_lattice.
struct refined_lattice_params {
    /// Coarse spacing over fine spacing: 2 for a 2:1 interface, 4 for 4:1.
    int ratio = 2;
    /// The refined region [lower, upper]^Dim, on lines of the coarse lattice, inside the box.
    ///@{
    double lower = 0.25, upper = 0.75;
    ///@}
    /// Canonical disorder in each zone, η of that zone's spacing (walls stay).
    double eta = 0.0;
    /// Seed of the disorder.
    std::uint64_t seed = 1;
    /// h_i = κ Δx_i, the spacing of particle i's zone.
    double kappa = 1.0;
};

/// The unit box's lattice of spacing Δx = 1/Np with the region [lower, upper]^Dim filled at
/// spacing Δx / ratio instead: the coarse particles outside the closed region, the fine ones
/// inside it (its faces included), so that the two meet at a ratio:1 interface. Particle i
/// has the volume Δx_i^Dim and the smoothing length κ Δx_i of its zone; particles on the box's
/// walls are boundary particles. The set's spacing() is the coarse Δx and its np() is Np,
/// so the box's walls are known to the assembly as for make_uniform_lattice.
/// \throws invalid_parameter when Np < 4, the ratio is outside 1 … 16, the region is not inside
///         the box on coarse lattice lines, or η is outside [0, 0.5)
template <class Scalar = double, int Dim = 2>
particle_set<Scalar, Dim> make_refined_lattice(std::int64_t np, refined_lattice_params prm = {})
{
    if (np < 4) throw invalid_parameter("make_refined_lattice: Np = " + std::to_string(np) + ", expected at least 4");
    if (prm.ratio < 1 || prm.ratio > 16)
        throw invalid_parameter("make_refined_lattice: ratio = " + std::to_string(prm.ratio) + ", expected 1 to 16");
    const double lo_cells = prm.lower * static_cast<double>(np), hi_cells = prm.upper * static_cast<double>(np);
    const auto lo = static_cast<std::int64_t>(lo_cells + 0.5), hi = static_cast<std::int64_t>(hi_cells + 0.5);
    if (!(prm.lower > 0.0 && prm.lower < prm.upper && prm.upper < 1.0) || std::abs(lo_cells - double(lo)) > 1e-9 ||
        std::abs(hi_cells - double(hi)) > 1e-9 || lo <= 0 || hi >= np || lo >= hi)
        throw invalid_parameter("make_refined_lattice: region [" + to_text(prm.lower) + ", " + to_text(prm.upper) +
                                "] at Np = " + std::to_string(np) +
                                ", expected 0 < lower < upper < 1 on lines of the coarse lattice (multiples of 1/Np)");
    canonical_disorder_params disorder{prm.eta, prm.seed};
    disorder.validate();
    using set_type = particle_set<Scalar, Dim>;
    const Scalar coarse = Scalar(1) / static_cast<Scalar>(np);
    const Scalar fine = coarse / static_cast<Scalar>(prm.ratio);

    // One zone: the lattice points i/m (i in [first, last] per axis) that `keep` accepts.
    auto zone = [&](std::int64_t m, std::int64_t first, std::int64_t last, Scalar spacing, std::uint64_t first_index,
                    auto keep) {
        typename set_type::coordinates_type c;
        std::vector<std::uint8_t> flags;
        std::array<std::int64_t, Dim> idx;
        idx.fill(first);
        while (true) {
            if (keep(idx)) {
                bool wall = false;
                for (std::size_t a = 0; a < Dim; ++a) {
                    c[a].push_back(static_cast<Scalar>(idx[a]) / static_cast<Scalar>(m));
                    wall = wall || idx[a] == 0 || idx[a] == m;
                }
                flags.push_back(wall ? set_type::boundary_bit : std::uint8_t(0));
            }
            std::size_t a = 0;
            while (a < Dim && idx[a] == last) idx[a++] = first;
            if (a == Dim) break;
            ++idx[a];
        }
        auto s = set_type::lattice(std::move(c), std::move(flags), spacing, np);
        apply_canonical_disorder(s, disorder, first_index);
        return s;
    };
    auto outside_region = [&](const std::array<std::int64_t, Dim>& i) {
        for (std::size_t a = 0; a < Dim; ++a)
            if (i[a] < lo || i[a] > hi) return true;
        return false;
    };
    const auto outer = zone(np, 0, np, coarse, 0, outside_region);
    const std::int64_t m = np * prm.ratio;
    const auto inner = zone(m, lo * prm.ratio, hi * prm.ratio, fine, outer.size(),
                            [](const std::array<std::int64_t, Dim>&) { return true; });

    typename set_type::coordinates_type c;
    std::vector<std::uint8_t> flags;
    std::vector<Scalar> volume, length;
    for (const auto* z : {&outer, &inner}) {
        const Scalar spacing = z == &outer ? coarse : fine;
        Scalar v = Scalar(1);
        for (int a = 0; a < Dim; ++a) v *= spacing;
        for (std::size_t p = 0; p < z->size(); ++p) {
            for (std::size_t a = 0; a < Dim; ++a) c[a].push_back(z->coordinate(static_cast<int>(a))[p]);
            flags.push_back(z->is_boundary(p) ? set_type::boundary_bit : std::uint8_t(0));
            volume.push_back(v);
            length.push_back(static_cast<Scalar>(prm.kappa) * spacing);
        }
    }
    auto set = set_type::lattice(std::move(c), std::move(flags), coarse, np);
    set.set_volumes(std::move(volume));
    set.set_smoothing_lengths(std::move(length));
    return set;
}

} // namespace sphaml::sph
