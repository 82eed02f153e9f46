#pragma once
/// \file
/// The discrete problem A ψ = b over the unknowns: the free particles and the boundary
/// particles of Neumann walls.

#include <cstddef>
#include <string>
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
    /// Unknown index of each particle, −1 for Dirichlet boundary particles.
    std::vector<Index> unknown_of_particle;
    /// Particle index of each unknown.
    std::vector<std::size_t> particle_of_unknown;
    /// Dirichlet value of each Dirichlet boundary particle (0 for the unknowns' particles).
    std::vector<Scalar> boundary_values;
    /// Wall-clock seconds of the assembly's phases: the neighbour search (cell list and row
    /// lengths) and the weights (the Laplacian's rows, sorted into CSR).
    ///@{
    double neighbour_seconds = 0.0, weight_seconds = 0.0;
    ///@}
    /// Whether ψ is fixed only up to a constant (Neumann data on every wall, with the scene's
    /// mean-zero normalisation): the first unknown's row is then ψ_0 = 0, which makes A
    /// regular, and remove_mean() gives the solution its mean of zero.
    bool mean_zero = false;
    /// What the assembly knows about the accuracy of this system that a converged solve cannot
    /// show: a treatment used where its order is known to drop (docs/verification.md). The
    /// one-call solve copies them into its report.
    std::vector<std::string> warnings;
    /// The factor by which ∂ψ_k/∂t enters row k of a time step (transient/): the factor the
    /// assembly scaled the equation row by (1 unless a wall halving or the operator's row
    /// scaling applies); for a Neumann wall's constraint row, its factor of f at the wall
    /// (negated), which the equation's time derivative enters through; 0 for a pinned or
    /// unassembled row. An implicit step solves (A + σ diag(w)) ψ = b + diag(w) h.
    std::vector<Scalar> time_weight;

    /// Subtracts the mean over the unknowns from ψ when mean_zero (otherwise leaves it).
    void remove_mean(std::vector<Scalar>& psi) const
    {
        if (!mean_zero || psi.empty()) return;
        Scalar sum = Scalar(0);
        for (const Scalar v : psi) sum += v;
        const Scalar mean = sum / static_cast<Scalar>(psi.size());
        for (Scalar& v : psi) v -= mean;
    }

    /// Number of unknowns: the free particles and the Neumann wall particles.
    Index unknowns() const { return matrix.rows(); }

    /// The field over all particles: ψ at the unknowns, g at Dirichlet boundary particles.
    std::vector<Scalar> full_field(const std::vector<Scalar>& psi) const
    {
        std::vector<Scalar> field(boundary_values);
        for (std::size_t k = 0; k < particle_of_unknown.size(); ++k) field[particle_of_unknown[k]] = psi[k];
        return field;
    }
};

} // namespace sphaml::sph
