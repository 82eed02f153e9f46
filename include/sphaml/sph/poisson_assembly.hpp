#pragma once
/// \file
/// Assembly of a scene's problem into CSR + diagonal index (Algorithm 1) for any Laplacian in
/// difference form L_i ψ = Σ_j c_ij (ψ_j − ψ_i), in named steps: number the unknowns, sample
/// the scene, find the neighbours (sphaml's search or the user's lists), mirror ghosts across
/// Neumann walls, count the rows, fill them.

#include <cstdint>
#include <string>
#include <utility>

#include "../core/error.hpp"
#include "../core/stopwatch.hpp"
#include "assembly_params.hpp"
#include "linear_system.hpp"
#include "neighbour_lists.hpp"
#include "pair_search.hpp"
#include "particle_fields.hpp"
#include "particle_set.hpp"
#include "point.hpp"
#include "poisson_rows.hpp"
#include "scene_concept.hpp"
#include "scene_samples.hpp"
#include "unknown_numbering.hpp"
#include "wall_ghosts.hpp"

namespace sphaml::sph {

namespace detail {
/// Prepares the Laplacian for the particles: their spacing, and their own volumes and
/// smoothing lengths where they carry them.
template <class Scalar, int Dim, class Laplacian>
void prepare_laplacian(Laplacian& laplacian, const particle_set<Scalar, Dim>& particles)
{
    const auto fields = fields_of(particles);
    if constexpr (requires { laplacian.prepare(particles.spacing(), fields); }) {
        laplacian.prepare(particles.spacing(), fields);
    } else {
        if (fields.any())
            throw invalid_parameter("assemble_poisson: the particles carry their own volumes or smoothing lengths, "
                                    "which the " + laplacian.name() + " operator does not take");
        laplacian.prepare(particles.spacing());
    }
}

template <class Index, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, const assembly_params& prm,
                                              const neighbour_lists* lists)
{
    static_assert(Laplacian::kernel_type::dimension == Dim,
                  "assemble_poisson: the Laplacian's kernel is normalised for another dimension than the particles'");
    prepare_laplacian(laplacian, particles);
    linear_system<Scalar, Index> sys;
    const wall_conditions walls = number_unknowns(particles, scene, sys, prm.time_dependent);
    const assembled_rows rows(prm, sys.particle_of_unknown.size(), sys.mean_zero);
    const auto samples = sample_scene(particles, scene, laplacian, sys);
    if (prm.time_dependent && samples.conductive && treatment_of(laplacian) == conductivity_treatment::interface_fit)
        throw invalid_parameter("assemble_poisson: the interface_fit treatment corrects a row by f at its neighbours "
                                "across the interface, and in a time step f holds dpsi/dt, unknown before the "
                                "solve; use interface_series or a mean for scene '" + scene.name() + "'");

    stopwatch clock;
    const pair_search<Scalar, Dim, Laplacian> search(particles, laplacian, static_cast<Scalar>(prm.cell_side), lists);
    if (prm.check_neighbour_lists) // a Dirichlet particle's row is not assembled
        search.check_lists([&](std::size_t p) { return sys.unknown_of_particle[p] >= 0; });
    // Neumann walls: an operator with wall rows (least squares) gives a wall particle the
    // constraint row of its own fit, ∂ψ/∂n = g_N; any other (Brookshaw) keeps the PDE row there
    // and sees mirror particles across the unit box's walls.
    const bool mirrors = !has_wall_rows<Laplacian, Scalar, Dim> && walls.dirichlet < particles.count_boundary() &&
                         !walls.neumann.empty();
    if (mirrors && particles.np() == 0)
        throw invalid_parameter("assemble_poisson: scene '" + scene.name() + "' has Neumann walls and the " +
                                laplacian.name() + " operator mirrors particles across them, which needs the "
                                "walls of the unit box (a lattice); use the least-squares operator on this layout");
    const wall_ghosts<Scalar, Dim, Scene, decltype(search), decltype(samples)> ghosts(
        particles, scene, search, samples, mirrors, laplacian.support_radius());
    if (sys.mean_zero) // ∇·(k ∇Ψ) = f: the source leaves through the walls as k ∂Ψ/∂n
        check_balance(
            particles, scene,
            [&](const point<Scalar, Dim>& x, const point<Scalar, Dim>& n) {
                return (samples.conductive ? samples.conductivity_at(x) : Scalar(1)) * samples.normal_flux(x, n);
            },
            [&](std::size_t p) { return outward_normal(particles, p); }, prm.balance_tolerance);

    const auto context = make_row_context(particles, scene, laplacian, search, ghosts, samples, walls, rows, sys,
                                          static_cast<Scalar>(prm.coincidence_factor) * particles.spacing());
    auto row_ptr = count_rows(context);
    sys.neighbour_seconds = clock.seconds();
    clock.restart();
    auto filled = fill_rows(context, row_ptr);
    refuse_bad_rows(context, row_ptr, filled);
    if (filled.jump_rows > 0)
        sys.warnings.push_back(jump_warning(filled.jump_rows, laplacian));
    sys.weight_seconds = clock.seconds();
    sys.matrix = sparse::csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(sys.rhs.size()),
                                                                  static_cast<Index>(sys.rhs.size()), std::move(row_ptr),
                                                                  std::move(filled.col), std::move(filled.val),
                                                                  std::move(filled.diag));
    return sys;
}

} // namespace detail

/// Assembles A ψ = b (A = −L, b = −f + boundary terms) for the free particles. For a scene
/// with a conductivity k, L approximates ∇·(k ∇ψ) through the Laplacian's
/// conductive_row_weights (k is evaluated once per particle, boundary particles included).
/// For a scene with Neumann walls their boundary particles are unknowns too: a Laplacian with
/// neumann_row_weights gives them its wall rows, any other sees mirrored particles across the
/// unit box's Neumann walls; with no Dirichlet particle left the scene must ask mean_zero().
///
/// \tparam Index      column index type of the matrix
/// \param particles   the particle set; its spacing() is the Δx of the Laplacian
/// \param scene       f and g of the problem
/// \param laplacian   a Laplacian with prepare(Δx), support_radius() and row_weights()
/// \param prm         the coincidence threshold, the rows to assemble, the balance tolerance
/// \throws invalid_particles  for coincident particles, a free particle with no neighbour,
///                            a source / boundary value that is not finite, or a
///                            conductivity that is not positive and finite
/// \throws invalid_parameter  when the unknowns do not fit Index or the Laplacian's
///                            parameters are out of range; for a Neumann problem with no
///                            Dirichlet particle that is not mean_zero(), or whose data do not
///                            balance; for mirrors on a layout that is not the unit box's lattice
template <class Index = std::int32_t, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm = {})
{
    return detail::assemble_poisson<Index>(particles, scene, std::move(laplacian), std::move(prm), nullptr);
}

/// As assemble_poisson above, with the user's neighbour lists in place of sphaml's search:
/// pairs beyond the operator's support are dropped, and lists that are not symmetric, or (with
/// prm.check_neighbour_lists) miss a pair inside the support, are refused naming the pair.
/// \throws invalid_particles  for bad lists, and as assemble_poisson above
template <class Index = std::int32_t, class Scalar, int Dim, class Scene, class Laplacian>
linear_system<Scalar, Index> assemble_poisson(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                              Laplacian laplacian, assembly_params prm, const neighbour_lists& lists)
{
    const neighbour_lists sorted = lists.validated(particles.size());
    return detail::assemble_poisson<Index>(particles, scene, std::move(laplacian), std::move(prm), &sorted);
}

} // namespace sphaml::sph
