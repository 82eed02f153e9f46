#pragma once
/// \file
/// PMIS: parallel modified independent set C/F splitting (De Sterck, Yang and Heys, SIMAX 2006).

#include <cstdint>
#include <vector>

#include "../../sparse/csr_matrix.hpp"
#include "../strength/strength_graph.hpp"
#include "cf_splitting.hpp"

namespace sphaml::aml {

namespace detail {

/// A fixed pseudo-random number in [0, 1) per point (splitmix64 of its index), so the
/// splitting is the same at any thread count and on every run.
inline double pmis_tie_breaker(std::int64_t i)
{
    std::uint64_t z = static_cast<std::uint64_t>(i) + 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    z ^= z >> 31;
    return static_cast<double>(z >> 11) * 0x1.0p-53;
}

/// Completes a splitting whose undecided points are still `undecided_point`: repeatedly
/// every undecided point whose weight w_i = |S_i^T| + rand_i beats every undecided neighbour
/// in S_i ∪ S_i^T becomes C, and every undecided point that depends strongly on a new C
/// point becomes F. Every round is a parallel pass that reads one state and writes the next.
/// An F point made here always depends strongly on a C point (Eq. 27 needs C_i ≠ ∅).
template <class Index>
void pmis_complete(const strength_graph<Index>& g, cf_splitting& cf)
{
    const std::int64_t n = g.size();
    std::vector<double> weight(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i)
        weight[i] = static_cast<double>(g.st_ptr[i + 1] - g.st_ptr[i]) + pmis_tie_breaker(i);
    // Undecided points that depend strongly on an existing C point are F from the start.
    cf_splitting next = cf;
#pragma omp parallel for schedule(static)
    for (std::int64_t i = 0; i < n; ++i) {
        if (cf[i] != undecided_point) continue;
        if (g.s_ptr[i + 1] == g.s_ptr[i] && g.st_ptr[i + 1] == g.st_ptr[i]) {
            next[i] = fine_point; // no strong couplings at all: nothing to interpolate from
            continue;
        }
        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
            if (cf[g.s[k]] == coarse_point) {
                next[i] = fine_point;
                break;
            }
    }
    cf = next;
    // A strict order (ties of the weight broken by index), so the heaviest undecided point is
    // always taken and every round makes progress.
    auto beats = [&](std::int64_t j, std::int64_t i) {
        return weight[j] > weight[i] || (weight[j] == weight[i] && j > i);
    };
    for (;;) {
        std::int64_t undecided = 0;
        // Independent set: local maxima of the weight among undecided neighbours.
#pragma omp parallel for schedule(static) reduction(+ : undecided)
        for (std::int64_t i = 0; i < n; ++i) {
            if (cf[i] != undecided_point) continue;
            ++undecided;
            bool best = true;
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1] && best; ++k) {
                const auto j = g.s[k];
                best = cf[j] != undecided_point || !beats(j, i);
            }
            for (auto k = g.st_ptr[i]; k < g.st_ptr[i + 1] && best; ++k) {
                const auto j = g.st[k];
                best = cf[j] != undecided_point || !beats(j, i);
            }
            if (best) next[i] = coarse_point;
        }
        if (undecided == 0) break;
        cf = next;
        // Undecided points that depend strongly on a C point become F.
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            if (cf[i] != undecided_point) continue;
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                if (cf[g.s[k]] == coarse_point) {
                    next[i] = fine_point;
                    break;
                }
        }
        cf = next;
    }
}

} // namespace detail

/// PMIS splitting (a policy like ruge_stueben_split). Parallel and deterministic: the same
/// splitting at any thread count. It coarsens harder than Ruge–Stüben (no second pass: two
/// strongly connected F points need not share a C point), so it pairs best with distance-two
/// interpolation (extended+i); with standard interpolation it lowers complexity at the price
/// of convergence.
struct pmis_split {
    /// PMIS has no parameters.
    struct params {
        /// Nothing to check.
        void validate() const {}
    };

    /// The PMIS splitting from the strength graph (A itself is not read).
    template <class Scalar, class Index>
    static cf_splitting split(const sparse::csr_matrix<Scalar, Index>& /*a*/, const strength_graph<Index>& g,
                              const params& /*prm*/)
    {
        cf_splitting cf(static_cast<std::size_t>(g.size()), undecided_point);
        detail::pmis_complete(g, cf);
        return cf;
    }
};

} // namespace sphaml::aml
