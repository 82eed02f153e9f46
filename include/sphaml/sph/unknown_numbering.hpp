#pragma once
/// \file
/// The assembly's first step: which particles are unknowns (the free ones, and the boundary
/// particles of Neumann walls), their numbering, and which of their rows a call assembles.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "assembly_params.hpp"
#include "linear_system.hpp"
#include "particle_set.hpp"
#include "scene_concept.hpp"

namespace sphaml::sph::detail {

/// Which boundary particles carry a Neumann condition, and how many keep a Dirichlet value.
struct wall_conditions {
    std::vector<std::uint8_t> neumann; ///< one flag per particle; empty for a scene without Neumann walls
    std::size_t dirichlet = 0;         ///< boundary particles with a Dirichlet value (Neumann scenes only)

    /// Whether particle p is on a Neumann wall.
    bool is_neumann(std::size_t p) const { return !neumann.empty() && neumann[p] != 0; }
};

/// Numbers the unknowns into sys (unknown_of_particle, particle_of_unknown, mean_zero): the free
/// particles and, for a scene with Neumann walls, its boundary particles there.
/// With `time_dependent` (assembly_params) a problem without Dirichlet particle is regular
/// and is neither refused nor made mean-zero.
/// \throws invalid_parameter for a Neumann problem with no Dirichlet particle that is not
/// mean_zero() nor time dependent, or unknowns that do not fit Index
template <class Scalar, int Dim, class Scene, class Index>
wall_conditions number_unknowns(const particle_set<Scalar, Dim>& particles, const Scene& scene,
                                linear_system<Scalar, Index>& sys, bool time_dependent = false)
{
    const std::size_t np = particles.size();
    wall_conditions walls;
    sys.unknown_of_particle.assign(np, Index(-1));
    if constexpr (scene::has_neumann_walls<Scene, Scalar, Dim>) {
        walls.neumann.assign(np, 0);
        for (std::size_t p = 0; p < np; ++p)
            if (particles.is_boundary(p)) {
                walls.neumann[p] = scene::is_neumann_at(scene, particles.point(p)) ? 1 : 0;
                walls.dirichlet += walls.neumann[p] ? 0 : 1;
            }
        if (walls.dirichlet == 0 && !time_dependent) {
            if (!scene::asks_mean_zero(scene))
                throw invalid_parameter("assemble_poisson: scene '" + scene.name() +
                                        "' has no Dirichlet particle: with Neumann data on every wall the problem is "
                                        "singular (psi + c solves it for every c); a scene that means it says so "
                                        "with mean_zero()");
            sys.mean_zero = true;
        }
    }
    auto is_unknown = [&](std::size_t p) { return !particles.is_boundary(p) || walls.is_neumann(p); };
    std::size_t n = 0;
    for (std::size_t p = 0; p < np; ++p)
        if (is_unknown(p)) ++n;
    if (n > static_cast<std::size_t>(std::numeric_limits<Index>::max()))
        throw invalid_parameter("assemble_poisson: " + std::to_string(n) +
                                " unknowns do not fit the index type (max " +
                                std::to_string(std::numeric_limits<Index>::max()) + ")");
    sys.particle_of_unknown.resize(n);
    for (std::size_t p = 0, k = 0; p < np; ++p)
        if (is_unknown(p)) {
            sys.unknown_of_particle[p] = static_cast<Index>(k);
            sys.particle_of_unknown[k++] = p;
        }
    return walls;
}

/// The rows a call assembles (the others get identity rows): prm's range and mask, less the
/// pinned first unknown of a mean-zero system (ψ_0 = 0 makes A regular).
class assembled_rows {
public:
    /// \throws invalid_parameter when row_begin > row_end or the mask is not one flag per unknown
    assembled_rows(const assembly_params& prm, std::size_t unknowns, bool mean_zero)
        : begin_(std::min(prm.row_begin, unknowns)), end_(std::min(prm.row_end, unknowns)), mask_(prm.row_mask),
          mean_zero_(mean_zero), time_dependent_(prm.time_dependent)
    {
        if (prm.row_begin > prm.row_end)
            throw invalid_parameter("assemble_poisson: row_begin = " + std::to_string(prm.row_begin) +
                                    " > row_end = " + std::to_string(prm.row_end) + ", expected row_begin <= row_end");
        if (!mask_.empty() && mask_.size() != unknowns)
            throw invalid_parameter("assemble_poisson: row_mask has " + std::to_string(mask_.size()) + " flags for " +
                                    std::to_string(unknowns) + " unknowns, expected one per unknown or none");
    }
    /// Whether unknown k's row is assembled.
    bool operator()(std::int64_t k) const
    {
        return static_cast<std::size_t>(k) >= begin_ && static_cast<std::size_t>(k) < end_ &&
               (mask_.empty() || mask_[static_cast<std::size_t>(k)] != 0) && !(mean_zero_ && k == 0);
    }
    /// Whether unknown u is a column: every unknown but the pinned ψ_0 = 0 of a mean-zero
    /// system, which contributes nothing (dropping it keeps A symmetric where the operator is).
    template <class Index>
    bool is_column(Index u) const
    {
        return u > 0 || (u == 0 && !mean_zero_);
    }
    /// Whether the rows will carry a time term (assembly_params::time_dependent), which holds
    /// every equation row to a value.
    bool time_dependent() const { return time_dependent_; }

private:
    std::size_t begin_, end_;
    const std::vector<std::uint8_t>& mask_;
    bool mean_zero_, time_dependent_;
};

} // namespace sphaml::sph::detail
