#pragma once
/// \file
/// The per-particle fields an operator may read: each particle's volume and smoothing length.

#include <algorithm>
#include <cstddef>
#include <vector>

namespace sphaml::sph {

/// Views of a particle set's optional per-particle volumes V_i and smoothing lengths h_i, as an
/// operator's prepare() takes them; a null pointer means the uniform value (Δx^d, κ Δx).
/// \tparam Scalar  floating-point type of the fields
template <class Scalar>
struct particle_fields {
    /// V_i per particle, or null.
    const std::vector<Scalar>* volume = nullptr;
    /// h_i per particle, or null.
    const std::vector<Scalar>* smoothing_length = nullptr;

    /// Whether any field is given.
    bool any() const { return volume != nullptr || smoothing_length != nullptr; }
    /// The pair length h_ij = (h_i + h_j) / 2 both operators use (only when smoothing_length
    /// is given): symmetric in i and j, so j is i's neighbour exactly when i is j's.
    Scalar pair_smoothing_length(std::size_t i, std::size_t j) const
    {
        return ((*smoothing_length)[i] + (*smoothing_length)[j]) / Scalar(2);
    }
    /// The mean volume V̄, or `otherwise` without volumes; exactly the common value when every
    /// volume is the same, so that V_i / V̄ is then 1 bit for bit.
    Scalar mean_volume(Scalar otherwise) const
    {
        if (!volume || volume->empty()) return otherwise;
        const auto& v = *volume;
        if (std::all_of(v.begin(), v.end(), [&](Scalar x) { return x == v.front(); })) return v.front();
        Scalar sum = Scalar(0);
        for (const Scalar x : v) sum += x;
        return sum / static_cast<Scalar>(v.size());
    }
    /// The largest smoothing length (only when smoothing_length is given).
    Scalar largest_smoothing_length() const
    {
        return smoothing_length->empty() ? Scalar(0)
                                         : *std::max_element(smoothing_length->begin(), smoothing_length->end());
    }
};

/// The fields of a particle set (one with has_volumes() / has_smoothing_lengths()).
template <class Particles>
particle_fields<typename Particles::scalar_type> fields_of(const Particles& particles)
{
    particle_fields<typename Particles::scalar_type> f;
    if (particles.has_volumes()) f.volume = &particles.volumes();
    if (particles.has_smoothing_lengths()) f.smoothing_length = &particles.smoothing_lengths();
    return f;
}

} // namespace sphaml::sph
