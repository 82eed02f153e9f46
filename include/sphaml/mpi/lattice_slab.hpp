#pragma once
/// \file
/// One rank's slab of the uniform lattice: the interior layers whose rows it owns, and the
/// halo layers it builds around them. Plain arithmetic, no MPI: any rank can work out any
/// rank's slab.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::mpi {

/// The share of rank `rank` of `ranks` in the lattice make_uniform_lattice<double, Dim>(np), cut into
/// slabs along the last axis (rows y_j in 2D, planes z_k in 3D).
///
/// Every interior layer 1 … Np−1 holds (Np−1)^(Dim−1) unknowns, so slabs of equal layer
/// counts (±1) balance the particles. Unknowns are numbered as in the serial assembly
/// (lexicographic over the free particles), so a slab's rows are one contiguous range of the
/// global numbering. The rank builds the particles of its owned layers and `halo` layers on
/// either side (clipped to the lattice), enough for every owned row's whole neighbourhood.
struct lattice_slab {
    int dim = 2;               ///< 2 or 3
    int rank = 0;              ///< this slab's rank
    int ranks = 1;             ///< the number of slabs
    std::int64_t np = 0;       ///< lattice resolution Np
    /// Interior layers whose rows this rank owns, first_owned_layer … last_owned_layer.
    ///@{
    std::int64_t first_owned_layer = 0, last_owned_layer = 0;
    ///@}
    /// Layers whose particles this rank builds (owned plus halo), first_layer … last_layer.
    ///@{
    std::int64_t first_layer = 0, last_layer = 0;
    ///@}
    /// Global rows (unknowns) owned: first_row … end_row − 1, of global_rows in all.
    ///@{
    std::int64_t first_row = 0, end_row = 0, global_rows = 0;
    ///@}
    /// Particles per layer, (Np+1)^(Dim−1), and unknowns per interior layer, (Np−1)^(Dim−1).
    ///@{
    std::int64_t particles_per_layer = 0, unknowns_per_layer = 0;
    ///@}

    /// Index, in the whole lattice, of the slab's first particle.
    std::int64_t first_particle() const { return first_layer * particles_per_layer; }
    /// Global number of the slab's first unknown (its first free particle, owned or halo).
    std::int64_t first_unknown() const { return (first_layer > 0 ? first_layer - 1 : 0) * unknowns_per_layer; }
    /// Rows owned.
    std::int64_t owned_rows() const { return end_row - first_row; }
};

/// Layers on each side of a slab that hold every neighbour of its particles: a neighbour lies
/// within the support radius ρ of a particle that moved at most ηΔx, and moved at most ηΔx
/// itself, so its layer is less than ρ/Δx + 2η layers away; ⌊ρ/Δx + 2η⌋ + 1 layers cover that
/// with one to spare for a neighbour whose distance rounds to just below ρ.
/// \throws invalid_parameter when ρ/Δx is not positive and finite or η is outside [0, 0.5)
inline std::int64_t halo_layers(double support_over_spacing, double eta)
{
    if (!(support_over_spacing > 0.0) || !std::isfinite(support_over_spacing))
        throw invalid_parameter("halo_layers: support radius / spacing = " + to_text(support_over_spacing) +
                                ", expected a positive finite value");
    if (!(eta >= 0.0 && eta < 0.5))
        throw invalid_parameter("halo_layers: eta = " + to_text(eta) + ", expected 0 <= eta < 0.5");
    return static_cast<std::int64_t>(std::floor(support_over_spacing + 2.0 * eta)) + 1;
}

/// The slab of rank `rank` of `ranks` with `halo` layers on each side.
/// \throws invalid_parameter when Dim is not 2 or 3, Np < 2, ranks < 1, rank outside
/// [0, ranks), more ranks than the Np−1 interior layers, or halo < 1
inline lattice_slab decompose_lattice(int dim, std::int64_t np, int ranks, int rank, std::int64_t halo)
{
    if (dim != 2 && dim != 3)
        throw invalid_parameter("decompose_lattice: dim = " + std::to_string(dim) + ", expected 2 or 3");
    if (np < 2) throw invalid_parameter("decompose_lattice: np = " + std::to_string(np) + ", expected np >= 2");
    if (ranks < 1)
        throw invalid_parameter("decompose_lattice: ranks = " + std::to_string(ranks) + ", expected at least 1");
    if (rank < 0 || rank >= ranks)
        throw invalid_parameter("decompose_lattice: rank = " + std::to_string(rank) + ", expected 0 <= rank < " +
                                std::to_string(ranks));
    const std::int64_t layers = np - 1; // interior layers, the ones with unknowns
    if (ranks > layers)
        throw invalid_parameter("decompose_lattice: ranks = " + std::to_string(ranks) + " for np = " +
                                std::to_string(np) + ", expected at most np - 1 = " + std::to_string(layers) +
                                " (one interior layer a rank at least)");
    if (halo < 1) throw invalid_parameter("decompose_lattice: halo = " + std::to_string(halo) + ", expected >= 1");

    lattice_slab s;
    s.dim = dim;
    s.rank = rank;
    s.ranks = ranks;
    s.np = np;
    s.particles_per_layer = dim == 3 ? (np + 1) * (np + 1) : np + 1;
    s.unknowns_per_layer = dim == 3 ? (np - 1) * (np - 1) : np - 1;
    const std::int64_t base = layers / ranks, extra = layers % ranks;
    const std::int64_t before = rank * base + std::min<std::int64_t>(rank, extra); // layers of lower ranks
    const std::int64_t mine = base + (rank < extra ? 1 : 0);
    s.first_owned_layer = 1 + before;
    s.last_owned_layer = s.first_owned_layer + mine - 1;
    s.first_layer = std::max<std::int64_t>(0, s.first_owned_layer - halo);
    s.last_layer = std::min<std::int64_t>(np, s.last_owned_layer + halo);
    s.first_row = before * s.unknowns_per_layer;
    s.end_row = (before + mine) * s.unknowns_per_layer;
    s.global_rows = layers * s.unknowns_per_layer;
    return s;
}

} // namespace sphaml::mpi
