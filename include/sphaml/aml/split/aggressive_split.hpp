#pragma once
/// \file
/// The second stage of aggressive coarsening (Stüben 2001, Sec. 7.1.2; hypre's agg_num_levels):
/// the C points of a first splitting are split again on their distance-two strong couplings.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../strength/strength_graph.hpp"
#include "cf_splitting.hpp"
#include "pmis_split.hpp"

namespace sphaml::aml {

/// The strength graph among the C points of `cf` (numbered in fine order): C point j is a
/// strong coupling of C point i when j ∈ S_i, or j ∈ S_k for an F point k ∈ S_i (a strong path
/// of length two through an F point; one path is enough, hypre's num_paths = 1).
template <class Index>
strength_graph<Index> distance_two_strength(const strength_graph<Index>& g, const cf_splitting& cf)
{
    const std::int64_t n = g.size();
    std::vector<Index> coarse_index(static_cast<std::size_t>(n), Index(-1));
    std::vector<std::int64_t> coarse_points;
    for (std::int64_t i = 0; i < n; ++i)
        if (cf[i] == coarse_point) {
            coarse_index[i] = static_cast<Index>(coarse_points.size());
            coarse_points.push_back(i);
        }
    const std::int64_t nc = static_cast<std::int64_t>(coarse_points.size());
    strength_graph<Index> g2;
    g2.s_ptr.assign(static_cast<std::size_t>(nc) + 1, 0);
    const std::int64_t block = 4096, blocks = (nc + block - 1) / block;
    std::vector<std::vector<Index>> part(static_cast<std::size_t>(blocks));
#pragma omp parallel
    {
        std::vector<std::int64_t> seen(static_cast<std::size_t>(nc), -1); // the row that added a point
        std::vector<Index> row;
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t b = 0; b < blocks; ++b) {
            for (std::int64_t r = b * block; r < std::min(nc, (b + 1) * block); ++r) {
                const std::int64_t i = coarse_points[static_cast<std::size_t>(r)];
                row.clear();
                auto add = [&](Index j) {
                    const Index c = coarse_index[j];
                    if (c >= 0 && c != r && seen[c] != r) {
                        seen[c] = r;
                        row.push_back(c);
                    }
                };
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                    const Index j = g.s[k];
                    if (cf[j] == coarse_point) add(j);
                    else
                        for (auto q = g.s_ptr[j]; q < g.s_ptr[j + 1]; ++q) add(g.s[q]);
                }
                std::sort(row.begin(), row.end());
                g2.s_ptr[r + 1] = static_cast<std::int64_t>(row.size());
                auto& mine = part[static_cast<std::size_t>(b)];
                mine.insert(mine.end(), row.begin(), row.end());
            }
        }
    }
    for (std::int64_t r = 0; r < nc; ++r) g2.s_ptr[r + 1] += g2.s_ptr[r];
    g2.s.reserve(static_cast<std::size_t>(g2.s_ptr[nc]));
    for (auto& mine : part) g2.s.insert(g2.s.end(), mine.begin(), mine.end());
    g2.build_transpose();
    return g2;
}

/// Aggressive coarsening of a first splitting: its C points are split again by PMIS on
/// distance_two_strength(); those that PMIS makes F join the F points. A C point with no
/// distance-two coupling stays C (its F neighbours need it). The result needs a long-range
/// interpolation (multipass_interpolation): an F point may have no strong C coupling left.
template <class Index>
cf_splitting aggressive_second_stage(const strength_graph<Index>& g, const cf_splitting& first)
{
    const strength_graph<Index> g2 = distance_two_strength(g, first);
    const std::int64_t nc = g2.size();
    cf_splitting second(static_cast<std::size_t>(nc), undecided_point);
    for (std::int64_t r = 0; r < nc; ++r)
        if (g2.s_ptr[r + 1] == g2.s_ptr[r] && g2.st_ptr[r + 1] == g2.st_ptr[r]) second[r] = coarse_point;
    detail::pmis_complete(g2, second);
    cf_splitting cf(first.size(), fine_point);
    std::int64_t r = 0;
    for (std::size_t i = 0; i < first.size(); ++i)
        if (first[i] == coarse_point) cf[i] = second[static_cast<std::size_t>(r++)];
    return cf;
}

} // namespace sphaml::aml
