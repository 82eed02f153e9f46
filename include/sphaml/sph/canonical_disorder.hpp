#pragma once
/// \file
/// Canonical disorder of Section 4.1 (Eq. 30): each free particle moves uniformly inside
/// a disc (a ball in 3D) of radius R = η Δx around its lattice position.

#include <algorithm>
#include <cstdint>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "particle_set.hpp"

namespace sphaml::sph {

namespace detail {
/// splitmix64: a counter-based generator, so particle p's displacement depends only on
/// (seed, p) — the same at any thread count and on any platform.
inline std::uint64_t splitmix64(std::uint64_t z)
{
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}
/// Uniform in [0, 1) with 53 random bits.
inline double unit_interval(std::uint64_t bits) { return static_cast<double>(bits >> 11) * 0x1.0p-53; }
} // namespace detail

/// Parameters of the canonical disorder.
struct canonical_disorder_params {
    /// η of Eq. (30); must lie in [0, 0.5) so that discs of neighbours never overlap.
    double eta = 0.499999;
    /// Seed of the counter-based generator: a particle's displacement depends only on the seed
    /// and its index.
    std::uint64_t seed = 1;

    /// \throws invalid_parameter when η is outside [0, 0.5)
    void validate() const
    {
        if (!(eta >= 0.0 && eta < 0.5))
            throw invalid_parameter("canonical disorder: eta = " + to_text(eta) + ", expected 0 <= eta < 0.5");
    }
};

/// Moves every particle that is neither a boundary particle nor a sensor to a point drawn
/// uniformly (by area in 2D, by volume in 3D) in the disc or ball of radius η Δx around its
/// current position. `first_index` is the index of particles[0] in the whole layout, so that
/// a part of it (a rank's slab) moves exactly as it does in the whole.
/// \throws invalid_parameter when η is outside [0, 0.5)
template <class Scalar, int Dim>
void apply_canonical_disorder(particle_set<Scalar, Dim>& particles, canonical_disorder_params prm,
                              std::uint64_t first_index = 0)
{
    prm.validate();
    if (prm.eta == 0.0) return;
    const Scalar radius = static_cast<Scalar>(prm.eta) * particles.spacing();
    const Scalar two_pi = Scalar(2) * math::pi<Scalar>();
    auto& x = particles.x();
    auto& y = particles.y();
    const auto n = static_cast<std::int64_t>(particles.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t p = 0; p < n; ++p) {
        const auto i = static_cast<std::size_t>(p);
        if (particles.is_boundary(i) || particles.is_sensor(i)) continue;
        const std::uint64_t key =
            detail::splitmix64(prm.seed) ^ ((first_index + static_cast<std::uint64_t>(p)) * 0xd1b54a32d192ed03ULL);
        const std::uint64_t a = detail::splitmix64(key), b = detail::splitmix64(a);
        const Scalar phi = two_pi * static_cast<Scalar>(detail::unit_interval(b));
        if constexpr (Dim == 2) {
            // r = R √u gives a uniform density over the disc's area.
            const Scalar r = radius * math::sqrt(static_cast<Scalar>(detail::unit_interval(a)));
            x[i] += r * math::cos(phi);
            y[i] += r * math::sin(phi);
        } else {
            // r = R ∛u over the ball's volume; cos θ uniform in [−1, 1] gives a uniform direction.
            const std::uint64_t c = detail::splitmix64(b);
            const Scalar r = radius * math::cbrt(static_cast<Scalar>(detail::unit_interval(a)));
            const Scalar cos_t = Scalar(2) * static_cast<Scalar>(detail::unit_interval(c)) - Scalar(1);
            const Scalar sin_t = math::sqrt(std::max(Scalar(0), Scalar(1) - cos_t * cos_t));
            x[i] += r * sin_t * math::cos(phi);
            y[i] += r * sin_t * math::sin(phi);
            particles.z()[i] += r * cos_t;
        }
    }
}

} // namespace sphaml::sph
