#pragma once
/// \file
/// Multipass interpolation (Stüben 2001, Sec. 7.2.2): the long-range interpolation that
/// aggressive coarsening needs, since there an F point may have no C point among its strong
/// couplings.

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <utility>
#include <vector>

#include "../../core/error.hpp"
#include "../../core/scalar.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "../split/cf_splitting.hpp"
#include "../strength/strength_graph.hpp"
#include "interpolation_rows.hpp"

namespace sphaml::aml {

/// Pass 1 interpolates every F point with a strong C coupling directly (the weights of
/// direct_interpolation); pass p interpolates every F point left that depends strongly on a
/// point of an earlier pass through that point's own interpolation:
///   w_i = Σ_{j ∈ N_i} (−α_i a_ij / a_ii) w_j,  α_i = Σ_{k≠i} a_ik⁻ / Σ_{j ∈ N_i} a_ij,
/// with N_i the strong couplings of i interpolated in passes before p (C points in pass 1).
/// A row of A with zero sum gets weights that sum to one, so constants are interpolated
/// exactly. Positive couplings are lumped into the diagonal, as direct interpolation does
/// when C_i has none (strong couplings are negative). An F point with no strong path to a C
/// point gets an empty row. Each row is truncated as soon as it is made, so that the rows
/// later passes build on stay short.
struct multipass_interpolation {
    /// Parameters of multipass interpolation.
    struct params {
        /// Optional truncation of weights below this fraction of the row's largest (0: off).
        double truncation = 0.0;
        /// At most this many weights per row, the largest kept (hypre's AggPMaxElmts; 0: no limit).
        int max_elements = 4;

        /// \throws invalid_parameter when truncation is outside [0, 1) or max_elements < 0
        void validate() const
        {
            detail::validate_truncation("multipass_interpolation", truncation);
            detail::validate_max_elements("multipass_interpolation", max_elements);
        }
    };

    /// P (n × number of C points) from A, its strength graph and the splitting; C points get
    /// identity rows. Rows of one pass are independent, so P is the same at any thread count.
    template <class Scalar, class Index>
    static sparse::csr_matrix<Scalar, Index> build(const sparse::csr_matrix<Scalar, Index>& a,
                                                   const strength_graph<Index>& g, const cf_splitting& cf,
                                                   const params& prm)
    {
        prm.validate();
        const std::int64_t n = static_cast<std::int64_t>(cf.size());
        const auto pass = passes(g, cf);
        std::int64_t last_pass = 0;
        for (auto p : pass) last_pass = std::max<std::int64_t>(last_pass, p);
        // Every row's weights, over the fine indices of C points; rows of pass p are appended
        // after pass p − 1's, so a row reads only rows that are complete.
        std::vector<std::int64_t> start(static_cast<std::size_t>(n), 0), length(static_cast<std::size_t>(n), 0);
        std::vector<Index> col;
        std::vector<Scalar> val;
        // Room for every row at its bound (or a few weights when unbounded): no regrowth, whose
        // copies and first touches of fresh pages cost more than the weights themselves.
        const std::size_t bound = static_cast<std::size_t>(prm.max_elements > 0 ? prm.max_elements : 8);
        col.reserve(static_cast<std::size_t>(n) * bound);
        val.reserve(static_cast<std::size_t>(n) * bound);
        for (std::int64_t i = 0; i < n; ++i)
            if (cf[i] == coarse_point) {
                start[i] = static_cast<std::int64_t>(col.size());
                length[i] = 1;
                col.push_back(static_cast<Index>(i));
                val.push_back(Scalar(1));
            }
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        // Per-thread scratch, made once for all passes.
        struct scratch {
            std::vector<Index> position; // of a C point in the row being built
            std::vector<char> in_n;      // j ∈ N_i
        };
        std::vector<scratch> scratch_of(static_cast<std::size_t>(std::max(1, omp_get_max_threads())));
        for (std::int64_t p = 1; p <= last_pass; ++p) {
            std::vector<std::int64_t> points;
            for (std::int64_t i = 0; i < n; ++i)
                if (pass[i] == p) points.push_back(i);
            const std::int64_t m = static_cast<std::int64_t>(points.size());
            const std::int64_t block = 1024, blocks = (m + block - 1) / block;
            struct block_rows {
                std::vector<std::int64_t> length;
                std::vector<Index> col;
                std::vector<Scalar> val;
            };
            std::vector<block_rows> out(static_cast<std::size_t>(blocks));
#pragma omp parallel
            {
                auto& mine_scratch = scratch_of[static_cast<std::size_t>(omp_get_thread_num())];
                if (mine_scratch.position.empty()) {
                    mine_scratch.position.assign(static_cast<std::size_t>(n), Index(-1));
                    mine_scratch.in_n.assign(static_cast<std::size_t>(n), 0);
                }
                auto& position = mine_scratch.position; // both are left as found after every row
                auto& in_n = mine_scratch.in_n;
                std::vector<std::pair<Index, Scalar>> row;
#pragma omp for schedule(dynamic, 1)
                for (std::int64_t b = 0; b < blocks; ++b) {
                    auto& mine = out[static_cast<std::size_t>(b)];
                    for (std::int64_t t = b * block; t < std::min(m, (b + 1) * block); ++t) {
                        const std::int64_t i = points[static_cast<std::size_t>(t)];
                        row.clear();
                        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                            if (pass[g.s[k]] >= 0 && pass[g.s[k]] < p) in_n[g.s[k]] = 1;
                        Scalar diag = Scalar(0), all_neg = Scalar(0), n_neg = Scalar(0);
                        for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                            if (ci[k] == i) diag += v[k];
                            else if (v[k] < Scalar(0)) {
                                all_neg += v[k];
                                if (in_n[ci[k]]) n_neg += v[k];
                            } else
                                diag += v[k]; // lumped
                        }
                        if (diag != Scalar(0) && n_neg != Scalar(0)) {
                            const Scalar alpha = all_neg / n_neg;
                            for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                                const auto j = ci[k];
                                if (j == i || !in_n[j] || !(v[k] < Scalar(0))) continue;
                                const Scalar w = -alpha * v[k] / diag;
                                for (auto q = start[j]; q < start[j] + length[j]; ++q) {
                                    const Index c = col[static_cast<std::size_t>(q)];
                                    if (position[c] < 0) {
                                        position[c] = static_cast<Index>(row.size());
                                        row.emplace_back(c, Scalar(0));
                                    }
                                    row[static_cast<std::size_t>(position[c])].second += w * val[static_cast<std::size_t>(q)];
                                }
                            }
                        }
                        for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) in_n[g.s[k]] = 0;
                        for (const auto& e : row) position[e.first] = Index(-1);
                        detail::truncate_row(row, prm.truncation, prm.max_elements);
                        std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
                        mine.length.push_back(static_cast<std::int64_t>(row.size()));
                        for (const auto& [c, w] : row) {
                            mine.col.push_back(c);
                            mine.val.push_back(w);
                        }
                    }
                }
            }
            std::int64_t t = 0;
            for (auto& mine : out) {
                std::size_t q = 0;
                for (const auto len : mine.length) {
                    const std::int64_t i = points[static_cast<std::size_t>(t++)];
                    start[i] = static_cast<std::int64_t>(col.size());
                    length[i] = len;
                    col.insert(col.end(), mine.col.begin() + static_cast<std::ptrdiff_t>(q),
                               mine.col.begin() + static_cast<std::ptrdiff_t>(q + static_cast<std::size_t>(len)));
                    val.insert(val.end(), mine.val.begin() + static_cast<std::ptrdiff_t>(q),
                               mine.val.begin() + static_cast<std::ptrdiff_t>(q + static_cast<std::size_t>(len)));
                    q += static_cast<std::size_t>(len);
                }
            }
        }
        // Fine order, columns renumbered to the coarse level (monotone, so rows stay sorted).
        const auto coarse = detail::coarse_numbering<Index>(cf);
        std::vector<std::int64_t> p_ptr(static_cast<std::size_t>(n) + 1, 0);
        for (std::int64_t i = 0; i < n; ++i) p_ptr[i + 1] = p_ptr[i] + length[i];
        std::vector<Index> p_col(static_cast<std::size_t>(p_ptr[n]));
        std::vector<Scalar> p_val(p_col.size());
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i)
            for (std::int64_t q = 0; q < length[i]; ++q) {
                p_col[p_ptr[i] + q] = coarse[col[start[i] + q]];
                p_val[p_ptr[i] + q] = val[start[i] + q];
            }
        return sparse::csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(n),
                                                               static_cast<Index>(count_coarse(cf)), std::move(p_ptr),
                                                               std::move(p_col), std::move(p_val));
    }

    /// The pass of every point: 0 for C points, p for an F point whose first strong coupling to
    /// an interpolated point appears in pass p − 1, −1 for an F point with no strong path to C.
    template <class Index>
    static std::vector<std::int64_t> passes(const strength_graph<Index>& g, const cf_splitting& cf)
    {
        const std::int64_t n = static_cast<std::int64_t>(cf.size());
        std::vector<std::int64_t> pass(static_cast<std::size_t>(n), -1);
        for (std::int64_t i = 0; i < n; ++i)
            if (cf[i] == coarse_point) pass[i] = 0;
        for (std::int64_t p = 1;; ++p) {
            std::int64_t added = 0;
            std::vector<std::int64_t> next = pass;
#pragma omp parallel for schedule(static) reduction(+ : added)
            for (std::int64_t i = 0; i < n; ++i) {
                if (pass[i] >= 0) continue;
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                    if (pass[g.s[k]] >= 0) {
                        next[i] = p;
                        ++added;
                        break;
                    }
            }
            if (added == 0) return pass;
            pass = std::move(next);
        }
    }
};

} // namespace sphaml::aml
