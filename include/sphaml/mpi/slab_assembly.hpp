#pragma once
/// \file
/// A rank's rows of the serial system, assembled from its slab of the lattice alone.

#include <cstdint>
#include <limits>
#include <string>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "../sph/canonical_disorder.hpp"
#include "../sph/lattice.hpp"
#include "../sph/linear_system.hpp"
#include "../sph/particle_set.hpp"
#include "../sph/poisson_assembly.hpp"
#include "lattice_slab.hpp"

namespace sphaml::mpi {

/// One rank's part of the system assemble_poisson builds on the whole lattice.
///
/// `local` is assemble_poisson on the slab's particles (owned and halo layers) with only the
/// owned rows assembled: local unknowns owned_begin … owned_end − 1 are the whole lattice's rows
/// first_row … end_row − 1, with the same weights in the same order, because each sees its whole
/// neighbourhood, the particles are the same (the disorder is counter-based on a particle's
/// index in the whole lattice) and the cell list visits them in the same order. The halo's
/// unknowns are columns only (identity rows in `local`).
template <class Scalar = double, int Dim = 2, class Index = std::int32_t>
struct slab_system {
    lattice_slab slab; ///< the layers and rows of this rank
    /// The particles of layers slab.first_layer … slab.last_layer.
    sph::particle_set<Scalar, Dim> particles;
    /// assemble_poisson on `particles`, in their local unknown numbering.
    sph::linear_system<Scalar, Index> local;
    /// The local unknowns whose rows this rank owns, owned_begin … owned_end − 1.
    ///@{
    Index owned_begin = 0, owned_end = 0;
    ///@}
    /// Wall-clock seconds to build and disorder the slab's particles.
    double particles_seconds = 0.0;

    /// The rows of a distributed part, as hypre_system and the distributed error read them:
    /// this rank's first global row, its number of rows, all ranks' rows, and the local
    /// unknown of its r-th row.
    ///@{
    std::int64_t first_row() const { return slab.first_row; }
    std::int64_t owned_rows() const { return slab.owned_rows(); }
    std::int64_t global_rows() const { return slab.global_rows; }
    Index owned_unknown(std::int64_t r) const { return static_cast<Index>(owned_begin + r); }
    ///@}
    /// Global unknown number of local unknown u (a column or a row of `local`).
    std::int64_t global_index(Index u) const { return slab.first_unknown() + static_cast<std::int64_t>(u); }
};

/// Builds the slab of rank `rank` of `ranks` of the lattice make_uniform_lattice<double, Dim>(np) moved
/// by `disorder`, and assembles its rows of the scene with `laplacian`.
/// \throws invalid_parameter as decompose_lattice, make_lattice_layers and assemble_poisson do
/// \throws invalid_particles as assemble_poisson does
template <class Scalar, int Dim, class Index = std::int32_t, class Scene, class Laplacian>
slab_system<Scalar, Dim, Index> assemble_lattice_slab(std::int64_t np, int ranks, int rank,
                                                      sph::canonical_disorder_params disorder, const Scene& scene,
                                                      Laplacian laplacian, sph::lattice_params lattice = {},
                                                      sph::assembly_params assembly = {})
{
    // The slab numbers the interior particles' rows; Neumann walls would add the wall
    // particles to the unknowns (and their mirrors need the whole box).
    static_assert(!scene::has_neumann_walls<Scene, Scalar, static_cast<std::size_t>(Dim)>,
                  "assemble_lattice_slab: scenes with Neumann walls are assembled on one process only");
    disorder.validate();
    if (np < 2) throw invalid_parameter("assemble_lattice_slab: np = " + std::to_string(np) + ", expected np >= 2");
    const Scalar spacing = Scalar(1) / static_cast<Scalar>(np);
    laplacian.prepare(spacing);
    const double support_over_spacing = static_cast<double>(laplacian.support_radius() / spacing);

    slab_system<Scalar, Dim, Index> s;
    s.slab = decompose_lattice(Dim, np, ranks, rank, halo_layers(support_over_spacing, disorder.eta));
    stopwatch clock;
    s.particles = sph::make_lattice_layers<Scalar, Dim, Index>(np, s.slab.first_layer, s.slab.last_layer, lattice);
    sph::apply_canonical_disorder(s.particles, disorder, static_cast<std::uint64_t>(s.slab.first_particle()));
    s.particles_seconds = clock.seconds();
    s.owned_begin = static_cast<Index>(s.slab.first_row - s.slab.first_unknown());
    s.owned_end = static_cast<Index>(s.slab.end_row - s.slab.first_unknown());
    assembly.row_begin = static_cast<std::size_t>(s.owned_begin);
    assembly.row_end = static_cast<std::size_t>(s.owned_end);
    s.local = sph::assemble_poisson<Index>(s.particles, scene, laplacian, assembly);
    if (s.owned_begin < 0 || s.owned_end > s.local.unknowns())
        throw invalid_parameter("assemble_lattice_slab: rank " + std::to_string(rank) + " owns local unknowns " +
                                std::to_string(s.owned_begin) + " to " + std::to_string(s.owned_end) + " of " +
                                std::to_string(s.local.unknowns()) + ", expected a range inside them");
    return s;
}

} // namespace sphaml::mpi
