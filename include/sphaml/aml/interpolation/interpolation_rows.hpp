#pragma once
/// \file
/// What every interpolation policy shares: the coarse numbering of C points, assembling
/// P row by row in parallel, and the optional truncation of small weights.

#include <algorithm>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../../core/error.hpp"
#include "../../core/prefault.hpp"
#include "../../core/scalar.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "../split/cf_splitting.hpp"

namespace sphaml::aml::detail {

/// Coarse index of every C point (−1 for F points), in fine order.
template <class Index>
std::vector<Index> coarse_numbering(const cf_splitting& cf)
{
    std::vector<Index> c(cf.size(), Index(-1));
    Index next = 0;
    for (std::size_t i = 0; i < cf.size(); ++i)
        if (cf[i] == coarse_point) c[i] = next++;
    return c;
}

/// Drops weights with |w| < t · max |w| of the row, then, when max_elements > 0, all but the
/// max_elements largest |w| (hypre's PMaxElmts), and rescales the rest so that the row sum is
/// kept (Stüben 2001, Sec. 7.2.4). t = 0 and max_elements = 0 keep all weights. Ties are
/// broken by column, so the result does not depend on the order the weights came in.
template <class Scalar, class Index>
void truncate_row(std::vector<std::pair<Index, Scalar>>& row, double t, int max_elements = 0)
{
    const bool by_count = max_elements > 0 && row.size() > static_cast<std::size_t>(max_elements);
    if ((t <= 0.0 && !by_count) || row.size() < 2) return;
    Scalar wmax = Scalar(0), sum = Scalar(0);
    for (const auto& e : row) {
        wmax = std::max(wmax, math::abs(e.second));
        sum += e.second;
    }
    const Scalar cut = static_cast<Scalar>(t) * wmax;
    std::size_t m = 0;
    for (const auto& e : row)
        if (math::abs(e.second) >= cut) row[m++] = e;
    row.resize(m);
    if (max_elements > 0 && row.size() > static_cast<std::size_t>(max_elements)) {
        std::nth_element(row.begin(), row.begin() + max_elements, row.end(), [](const auto& x, const auto& y) {
            const auto ax = math::abs(x.second), ay = math::abs(y.second);
            return ax > ay || (ax == ay && x.first < y.first);
        });
        row.resize(static_cast<std::size_t>(max_elements));
    }
    Scalar kept = Scalar(0);
    for (const auto& e : row) kept += e.second;
    if (kept != Scalar(0))
        for (auto& e : row) e.second *= sum / kept;
}

/// The `max_elements` parameter every interpolation policy shares.
inline void validate_max_elements(const char* policy, int max_elements)
{
    if (max_elements < 0)
        throw invalid_parameter(std::string(policy) + ": max_elements = " + std::to_string(max_elements) +
                                ", expected >= 0 (0: no limit)");
}

/// The `truncation` parameter every interpolation policy shares.
inline void validate_truncation(const char* policy, double t)
{
    if (!(t >= 0.0 && t < 1.0))
        throw invalid_parameter(std::string(policy) + ": truncation = " + to_text(t) + ", expected 0 <= truncation < 1");
}

/// P (n × n_c) from a row functor `fine_row(state, i, out)` that fills the weights of F point
/// i as (fine index of a C point, weight) pairs, with `state` a per-thread scratch made by
/// `make_state()`; C points get the identity row, columns are renumbered to the coarse level.
/// Rows are independent, so P is the same at any thread count.
template <class Scalar, class Index, class MakeState, class FineRow>
sparse::csr_matrix<Scalar, Index> assemble_prolongation(const cf_splitting& cf, double truncation, int max_elements,
                                                        MakeState make_state, FineRow fine_row)
{
    const auto coarse = coarse_numbering<Index>(cf);
    const auto n_coarse = static_cast<Index>(count_coarse(cf));
    const std::int64_t n = static_cast<std::int64_t>(cf.size());
    auto rp = sphaml::detail::prefaulted_vector<std::int64_t>(static_cast<std::size_t>(n) + 1);
    // Two passes over thread-independent blocks: weights into per-block buffers, then copy.
    // Columns and weights apart: a (column, weight) pair would take 16 bytes, not 12.
    const std::int64_t block = 4096, blocks = (n + block - 1) / block;
    struct block_buffer {
        std::vector<Index> col;
        std::vector<Scalar> val;
    };
    std::vector<block_buffer> buffer(static_cast<std::size_t>(blocks));
#pragma omp parallel
    {
        std::vector<std::pair<Index, Scalar>> row;
        auto state = make_state();
#pragma omp for schedule(dynamic, 1)
        for (std::int64_t b = 0; b < blocks; ++b) {
            auto& out = buffer[b];
            for (std::int64_t i = b * block; i < std::min(n, (b + 1) * block); ++i) {
                row.clear();
                if (cf[i] == coarse_point) row.emplace_back(coarse[i], Scalar(1));
                else {
                    fine_row(state, i, row);
                    for (auto& e : row) e.first = coarse[e.first];
                    truncate_row(row, truncation, max_elements);
                    std::sort(row.begin(), row.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
                }
                rp[i + 1] = static_cast<std::int64_t>(row.size());
                for (const auto& [c, w] : row) {
                    out.col.push_back(c);
                    out.val.push_back(w);
                }
            }
        }
    }
    for (std::int64_t i = 0; i < n; ++i) rp[i + 1] += rp[i];
    auto col = sphaml::detail::prefaulted_vector<Index>(static_cast<std::size_t>(rp[n]));
    auto val = sphaml::detail::prefaulted_vector<Scalar>(col.size());
#pragma omp parallel for schedule(static)
    for (std::int64_t b = 0; b < blocks; ++b) {
        auto& mine = buffer[static_cast<std::size_t>(b)];
        std::copy(mine.col.begin(), mine.col.end(), col.begin() + rp[b * block]);
        std::copy(mine.val.begin(), mine.val.end(), val.begin() + rp[b * block]);
        std::vector<Index>().swap(mine.col); // freed as it goes: the buffers are as large as P
        std::vector<Scalar>().swap(mine.val);
    }
    return sparse::csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(n), n_coarse, std::move(rp),
                                                           std::move(col), std::move(val));
}

} // namespace sphaml::aml::detail
