#pragma once
/// \file
/// The discrete Dirichlet problem A ψ = b over the free (non-boundary) particles.

#include <cstddef>
#include <vector>

#include "../sparse/csr_matrix.hpp"

namespace sphaml::sph {

/// Result of assembling a scene on a particle set.
///
/// A = −L with L the discrete Laplacian (so A has a positive diagonal), b = −f plus the
/// boundary particles' Dirichlet contributions. Unknown k is particle particle_of_unknown[k];
/// unknowns follow the particles' storage order (lexicographic on lattices, as in the paper).
template <class Scalar = double, class Index = std::int32_t>
struct linear_system {
    /// A = −L over the unknowns, CSR with the diagonal index AD.
    sparse::csr_matrix<Scalar, Index> matrix;
    /// b = −f plus the boundary particles' Dirichlet contributions.
    std::vector<Scalar> rhs;
    /// Unknown index of each particle, −1 for boundary particles.
    std::vector<Index> unknown_of_particle;
    /// Particle index of each unknown.
    std::vector<std::size_t> particle_of_unknown;
    /// Dirichlet value of each boundary particle (0 for free particles).
    std::vector<Scalar> boundary_values;
    /// Wall-clock seconds of the assembly's phases: the neighbour search (cell list and row
    /// lengths) and the weights (the Laplacian's rows, sorted into CSR).
    ///@{
    double neighbour_seconds = 0.0, weight_seconds = 0.0;
    ///@}

    /// Number of unknowns: the free particles.
    Index unknowns() const { return matrix.rows(); }

    /// The field over all particles: ψ at free particles, g at boundary particles.
    std::vector<Scalar> full_field(const std::vector<Scalar>& psi) const
    {
        std::vector<Scalar> field(boundary_values);
        for (std::size_t k = 0; k < particle_of_unknown.size(); ++k) field[particle_of_unknown[k]] = psi[k];
        return field;
    }
};

} // namespace sphaml::sph
