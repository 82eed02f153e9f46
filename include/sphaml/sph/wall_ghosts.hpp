#pragma once
/// \file
/// Mirror (ghost) particles across the unit box's Neumann walls, for an operator without wall
/// rows of its own (Brookshaw), and the outward normal of a wall particle.

#include <array>
#include <cstddef>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "particle_set.hpp"
#include "point.hpp"
#include "scene_concept.hpp"

namespace sphaml::sph::detail {

/// The outward normal of wall particle p: the particle set's own, or on the unit box's lattice
/// the normalised sum of the normals of the walls it lies on.
/// \throws invalid_particles for a particle of another layout without normals, or a lattice
/// particle on no wall
template <class Scalar, int Dim>
point<Scalar, Dim> outward_normal(const particle_set<Scalar, Dim>& particles, std::size_t p)
{
    if (particles.has_normals()) return particles.normal(p);
    if (particles.np() == 0)
        throw invalid_particles("assemble_poisson: Neumann particle " + std::to_string(p) + " at " +
                                point_text(particles.point(p)) +
                                " has no normal: give the particle set its normals (set_normals)");
    const auto x = particles.point(p);
    point<Scalar, Dim> nrm{};
    Scalar len2 = Scalar(0);
    for (std::size_t a = 0; a < Dim; ++a) {
        nrm[a] = x[a] == Scalar(0) ? Scalar(-1) : x[a] == Scalar(1) ? Scalar(1) : Scalar(0);
        len2 += nrm[a] * nrm[a];
    }
    if (len2 == Scalar(0))
        throw invalid_particles("assemble_poisson: Neumann particle " + std::to_string(p) + " at " + point_text(x) +
                                " is on no wall of the unit box");
    for (auto& v : nrm) v /= math::sqrt(len2);
    return nrm;
}

/// The mirrors of a row's neighbours across the unit box's Neumann walls: the mirror j' of j
/// has ψ_j' = ψ_j + 2 d_j g_N, d_j the distance of j to the wall (second order for a flat
/// wall), with images across two or three walls at the box's Neumann edges and corners.
/// \tparam Search   the assembly's pair_search (its cell list and pair supports)
/// \tparam Samples  the sampled scene (g_N through normal_flux)
template <class Scalar, int Dim, class Scene, class Search, class Samples>
class wall_ghosts {
public:
    /// \param active   whether rows see mirrors (Neumann walls and an operator without wall rows)
    /// \param support  the operator's support radius: walls closer than it are mirrored
    wall_ghosts(const particle_set<Scalar, Dim>& particles, const Scene& scene, const Search& search,
                const Samples& samples, bool active, Scalar support)
        : particles_(particles), scene_(scene), search_(search), samples_(samples), active_(active), support_(support)
    {
    }

    /// Whether rows see mirrors at all.
    bool active() const { return active_; }

    /// Calls f(ghost neighbour, ψ_j' − ψ_j) for every mirror j' within the support of i (q.r =
    /// r²): the images across one wall (ψ_j' − ψ_j = 2 d_j g_N) and, near an edge or corner of
    /// two or three Neumann walls, across each of them in turn (the sum of those terms).
    template <class F>
    void for_each(std::size_t i, F&& f) const
    {
        if (!active_) return;
        const auto xi = particles_.point(i);
        // near[a]: −1 (no image across axis a) or the wall x_a = 0 or 1 within the support
        std::array<int, Dim> near{};
        for (std::size_t a = 0; a < Dim; ++a) {
            near[a] = -1;
            if (xi[a] < support_) near[a] = 0;
            else if (Scalar(1) - xi[a] < support_) near[a] = 1;
        }
        for (unsigned mask = 1; mask < (1u << Dim); ++mask) {
            bool usable = true;
            auto mirror = xi;
            for (std::size_t a = 0; a < Dim; ++a)
                if (mask & (1u << a)) {
                    if (near[a] < 0) usable = false;
                    else mirror[a] = Scalar(2 * near[a]) - xi[a];
                }
            if (!usable) continue;
            search_.cells().for_each_neighbour(mirror, [&](std::size_t j, point<Scalar, Dim> d, Scalar r2) {
                if (r2 == Scalar(0)) return; // i on the walls: its own image is itself
                if (!search_.in_support(i, j, r2)) return;
                const auto xj = particles_.point(j);
                Scalar jump = Scalar(0);
                for (std::size_t a = 0; a < Dim; ++a) {
                    if (!(mask & (1u << a))) continue;
                    const Scalar side = Scalar(near[a]);
                    const Scalar dj = math::abs(xj[a] - side);
                    if (dj == Scalar(0)) return; // j on this wall: this image is a lower one's
                    auto foot = xj;
                    foot[a] = side;
                    if (!scene::is_neumann_at(scene_, foot)) return; // a Dirichlet wall: no images
                    point<Scalar, Dim> outward{};
                    outward[a] = near[a] == 0 ? Scalar(-1) : Scalar(1);
                    jump += Scalar(2) * dj * samples_.normal_flux(foot, outward);
                    d[a] = -d[a]; // x_i − x_j' from x_i' − x_j
                }
                f(neighbour<Scalar, Dim>{j, d, r2}, jump);
            });
        }
    }

private:
    const particle_set<Scalar, Dim>& particles_;
    const Scene& scene_;
    const Search& search_;
    const Samples& samples_;
    bool active_;
    Scalar support_;
};

} // namespace sphaml::sph::detail
