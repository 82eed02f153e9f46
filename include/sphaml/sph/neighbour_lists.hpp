#pragma once
/// \file
/// A user's neighbour lists in CSR form, for an assembly that does not search.

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "cell_list.hpp"
#include "particle_set.hpp"

namespace sphaml::sph {

/// The neighbours of every particle as an SPH code holds them: particle i's neighbours are
/// indices[offsets[i]] … indices[offsets[i + 1] − 1]. A list may hold pairs beyond the
/// operator's support (a Verlet list with a skin): the assembly drops them. It must hold every
/// pair inside the support, in both directions; i itself may appear and is skipped.
struct neighbour_lists {
    /// offsets[i] … offsets[i + 1]: where particle i's neighbours are; size particles + 1.
    std::vector<std::int64_t> offsets;
    /// The neighbours' indices.
    std::vector<std::int64_t> indices;

    /// Number of particles the lists are for.
    std::size_t size() const { return offsets.empty() ? 0 : offsets.size() - 1; }

    /// Calls f(j) for every neighbour j of particle i, in the list's order.
    template <class F>
    void for_each(std::size_t i, F&& f) const
    {
        for (auto k = offsets[i]; k < offsets[i + 1]; ++k) f(static_cast<std::size_t>(indices[static_cast<std::size_t>(k)]));
    }

    /// Whether j is in particle i's list (the lists sorted by sorted_copy()).
    bool contains_sorted(std::size_t i, std::size_t j) const
    {
        const auto first = indices.begin() + offsets[i], last = indices.begin() + offsets[i + 1];
        return std::binary_search(first, last, static_cast<std::int64_t>(j));
    }

    /// The same lists with each particle's neighbours sorted and repeats removed.
    neighbour_lists sorted_copy() const
    {
        neighbour_lists s;
        s.offsets.assign(offsets.size(), 0);
        s.indices.reserve(indices.size());
        for (std::size_t i = 0; i < size(); ++i) {
            const auto first = s.indices.size();
            s.indices.insert(s.indices.end(), indices.begin() + offsets[i], indices.begin() + offsets[i + 1]);
            std::sort(s.indices.begin() + static_cast<std::ptrdiff_t>(first), s.indices.end());
            s.indices.erase(std::unique(s.indices.begin() + static_cast<std::ptrdiff_t>(first), s.indices.end()),
                            s.indices.end());
            s.offsets[i + 1] = static_cast<std::int64_t>(s.indices.size());
        }
        return s;
    }

    /// Checks the shape for `particles` particles and that the lists are symmetric (j in i's
    /// list exactly when i is in j's), and returns them sorted, repeats removed (sorted_copy).
    /// \throws invalid_particles naming the first bad offset, index or one-sided pair
    neighbour_lists validated(std::size_t particles) const
    {
        if (offsets.size() != particles + 1)
            throw invalid_particles("neighbour_lists: " + std::to_string(offsets.size()) + " offsets for " +
                                    std::to_string(particles) + " particles, expected " + std::to_string(particles + 1));
        if (offsets.front() != 0 || offsets.back() != static_cast<std::int64_t>(indices.size()))
            throw invalid_particles("neighbour_lists: offsets run from " + std::to_string(offsets.front()) + " to " +
                                    std::to_string(offsets.back()) + ", expected 0 to the " +
                                    std::to_string(indices.size()) + " indices");
        for (std::size_t i = 0; i < particles; ++i)
            if (offsets[i + 1] < offsets[i])
                throw invalid_particles("neighbour_lists: offsets of particle " + std::to_string(i) + " decrease (" +
                                        std::to_string(offsets[i]) + " to " + std::to_string(offsets[i + 1]) + ")");
        for (std::size_t k = 0; k < indices.size(); ++k)
            if (indices[k] < 0 || indices[k] >= static_cast<std::int64_t>(particles))
                throw invalid_particles("neighbour_lists: index " + std::to_string(indices[k]) + " at position " +
                                        std::to_string(k) + ", expected 0 to " + std::to_string(particles - 1));
        const neighbour_lists s = sorted_copy();
        for (std::size_t i = 0; i < particles; ++i)
            for (auto k = s.offsets[i]; k < s.offsets[i + 1]; ++k) {
                const auto j = static_cast<std::size_t>(s.indices[static_cast<std::size_t>(k)]);
                if (j != i && !s.contains_sorted(j, i))
                    throw invalid_particles("neighbour_lists: particle " + std::to_string(j) + " is in the list of " +
                                            std::to_string(i) + " but " + std::to_string(i) + " is not in the list of " +
                                            std::to_string(j) + ", expected symmetric lists");
            }
        return s;
    }
};

/// sphaml's own search as lists: every pair closer than `radius`, both directions, each list
/// sorted (for an assembly that reuses one search, or lists with a skin kept over steps).
/// \throws invalid_parameter when the radius is not positive and finite
template <class Scalar, int Dim>
neighbour_lists find_neighbour_lists(const particle_set<Scalar, Dim>& particles, Scalar radius)
{
    const cell_list<Scalar, Dim> cells(particles.coordinates(), radius);
    neighbour_lists lists;
    lists.offsets.reserve(particles.size() + 1);
    lists.offsets.push_back(0);
    for (std::size_t i = 0; i < particles.size(); ++i) {
        const auto first = lists.indices.size();
        auto add = [&](std::size_t j) {
            if (j != i) lists.indices.push_back(static_cast<std::int64_t>(j));
        };
        cells.for_each_neighbour(particles.point(i), [&](std::size_t j, const point<Scalar, Dim>&, Scalar) { add(j); });
        std::sort(lists.indices.begin() + static_cast<std::ptrdiff_t>(first), lists.indices.end());
        lists.offsets.push_back(static_cast<std::int64_t>(lists.indices.size()));
    }
    return lists;
}

} // namespace sphaml::sph
