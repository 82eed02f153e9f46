#pragma once
/// \file
/// The assembly's neighbour step: the pairs of a row, found by sphaml's cell list or read from
/// the user's neighbour lists, each inside its own support.

#include <cstddef>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "cell_list.hpp"
#include "neighbour_lists.hpp"
#include "particle_set.hpp"
#include "point.hpp"

namespace sphaml::sph::detail {

/// The neighbours of particle i within the Laplacian's support: for_each(i, f) calls
/// f(neighbour) with q.r = r² (the particle itself included when it comes from the search).
/// With per-particle smoothing lengths a pair counts only inside its own support R h_ij.
template <class Scalar, int Dim, class Laplacian>
class pair_search {
public:
    /// \param cell_side  the cell list's side (0: automatic)
    /// \param lists      the user's lists (sorted, repeats removed), or null for sphaml's search
    pair_search(const particle_set<Scalar, Dim>& particles, const Laplacian& laplacian, Scalar cell_side,
                const neighbour_lists* lists)
        : particles_(particles), laplacian_(laplacian), cells_(particles.coordinates(), laplacian.support_radius(), cell_side),
          lists_(lists)
    {
    }

    /// The cell list (also searched around mirror points).
    const cell_list<Scalar, Dim>& cells() const { return cells_; }

    /// Whether the pair i, j at squared distance r2 is inside its own support.
    bool in_support(std::size_t i, std::size_t j, Scalar r2) const
    {
        if constexpr (requires { laplacian_.variable_support(); }) {
            if (laplacian_.variable_support()) {
                const Scalar s = laplacian_.pair_support(i, j);
                return r2 < s * s;
            }
        }
        return true;
    }

    /// sphaml's search around particle i.
    template <class F>
    void search(std::size_t i, F&& f) const
    {
        cells_.for_each_neighbour(particles_.point(i), [&](std::size_t j, const point<Scalar, Dim>& d, Scalar r2) {
            if (in_support(i, j, r2)) f(neighbour<Scalar, Dim>{j, d, r2});
        });
    }

    /// The neighbours of i: the user's list (pairs beyond the support dropped, the offsets as
    /// the search computes them) or sphaml's search.
    template <class F>
    void for_each(std::size_t i, F&& f) const
    {
        if (!lists_) return search(i, f);
        const auto xi = particles_.point(i);
        const Scalar radius2 = cells_.radius() * cells_.radius();
        lists_->for_each(i, [&](std::size_t j) {
            neighbour<Scalar, Dim> q{j, difference(xi, particles_.point(j)), Scalar(0)};
            q.r = squared_norm(q.d);
            if (j != i && q.r < radius2 && in_support(i, j, q.r)) f(q);
        });
    }

    /// With the user's lists: refuses them when the search finds a pair inside the support
    /// that a row's list misses (rows of the particles for which `has_row` holds).
    /// \throws invalid_particles naming the pair
    template <class HasRow>
    void check_lists(HasRow has_row) const
    {
        if (!lists_) return;
        for (std::size_t i = 0; i < particles_.size(); ++i) {
            if (!has_row(i)) continue;
            search(i, [&](const neighbour<Scalar, Dim>& q) {
                if (q.j != i && !lists_->contains_sorted(i, q.j))
                    throw invalid_particles("assemble_poisson: particles " + std::to_string(i) + " and " +
                                            std::to_string(q.j) + " are " + to_text(math::sqrt(q.r)) +
                                            " apart, inside the operator's support, but " + std::to_string(q.j) +
                                            " is not in the neighbour list of " + std::to_string(i));
            });
        }
    }

private:
    const particle_set<Scalar, Dim>& particles_;
    const Laplacian& laplacian_;
    cell_list<Scalar, Dim> cells_;
    const neighbour_lists* lists_;
};

} // namespace sphaml::sph::detail
