#pragma once
/// \file
/// Whether every connected component of the unknowns reaches a fixed value: a Dirichlet
/// particle, or the pinned unknown of a mean-zero system. A component that reaches none is
/// fixed only up to a constant (its rows sum to zero), so its system is singular, whatever the
/// solver later says of it.

#include <cstddef>
#include <cstdint>
#include <numeric>
#include <optional>
#include <vector>

namespace sphaml::sph {

/// A component of the unknowns that reaches no fixed value.
struct unanchored_component {
    std::size_t size = 0;          ///< its number of unknowns
    std::size_t first_unknown = 0; ///< its lowest unknown
    std::size_t components = 0;    ///< how many components the unknowns form in all
};

/// Finds the first component (by lowest unknown) that reaches no fixed value.
/// \param n           number of unknowns
/// \param for_each_edge  for_each_edge(k, link) calls link(j) for every unknown j coupled to
///                    unknown k (either direction suffices: the coupling is taken as undirected)
/// \param anchored    one flag per unknown: its row couples to a fixed value
/// \return nullopt when every component is anchored
template <class EdgeVisitor>
std::optional<unanchored_component> find_unanchored_component(std::size_t n, EdgeVisitor&& for_each_edge,
                                                              const std::vector<std::uint8_t>& anchored)
{
    std::vector<std::size_t> parent(n);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&parent](std::size_t k) {
        while (parent[k] != k) { // path halving
            parent[k] = parent[parent[k]];
            k = parent[k];
        }
        return k;
    };
    for (std::size_t k = 0; k < n; ++k)
        for_each_edge(k, [&](std::size_t j) {
            if (j >= n || j == k) return;
            std::size_t a = find(k), b = find(j);
            if (a == b) return;
            if (a < b) std::swap(a, b);
            parent[a] = b; // the root is the component's lowest unknown
        });
    std::vector<std::uint8_t> root_anchored(n, 0);
    std::vector<std::size_t> size(n, 0);
    std::size_t components = 0;
    for (std::size_t k = 0; k < n; ++k) {
        const std::size_t r = find(k);
        if (r == k) ++components;
        ++size[r];
        if (anchored[k]) root_anchored[r] = 1;
    }
    for (std::size_t k = 0; k < n; ++k)
        if (parent[k] == k && !root_anchored[k]) return unanchored_component{size[k], k, components};
    return std::nullopt;
}

} // namespace sphaml::sph
