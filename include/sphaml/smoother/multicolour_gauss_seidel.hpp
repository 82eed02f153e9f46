#pragma once
/// \file
/// Multicolour Gauss–Seidel: rows of one colour are independent and updated in parallel.

#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/vector_ops.hpp"

namespace sphaml::smoother {

/// Greedy colouring of the matrix graph in row order: row i takes the smallest colour that no
/// column j of row i already has. No row then reads a value of its own colour, whatever the
/// pattern's symmetry, because a later row j that reads i checks i's colour in turn.
template <class Index>
std::vector<std::int32_t> greedy_colouring(const std::vector<std::int64_t>& row_ptr, const std::vector<Index>& col_idx,
                                           std::int64_t rows)
{
    std::vector<std::int32_t> colour(static_cast<std::size_t>(rows), -1);
    std::vector<std::int64_t> used_by; // used_by[c] == i: colour c is taken by a neighbour of row i
    for (std::int64_t i = 0; i < rows; ++i) {
        for (auto k = row_ptr[i]; k < row_ptr[i + 1]; ++k) {
            const auto c = colour[static_cast<std::size_t>(col_idx[k])];
            if (c >= 0) used_by[static_cast<std::size_t>(c)] = i;
        }
        std::int32_t c = 0;
        while (c < static_cast<std::int32_t>(used_by.size()) && used_by[static_cast<std::size_t>(c)] == i) ++c;
        if (c == static_cast<std::int32_t>(used_by.size())) used_by.push_back(-1);
        colour[static_cast<std::size_t>(i)] = c;
    }
    return colour;
}

/// Gauss–Seidel in colour order (a greedy colouring, computed once per level at set-up):
/// inside a colour every row reads only rows of other colours, so the rows of a colour are
/// updated in parallel and the result is bit-identical at any thread count. `symmetric`
/// follows the forward colour order with the reverse one, which makes the cycle symmetric
/// for CG. Its ordering differs from lexicographic GS, so its smoothing factor differs a little.
template <class Scalar = double, class Index = std::int32_t>
class multicolour_gauss_seidel {
public:
    /// Parameters of multicolour Gauss–Seidel.
    struct params {
        /// Follow each forward sweep with a backward one (the colours in reverse order).
        bool symmetric = false;
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    multicolour_gauss_seidel() = default;
    /// Set-up for A: its greedy colouring and the rows of each colour.
    multicolour_gauss_seidel(const matrix& a, params prm = {}) : prm_(prm)
    {
        const std::int64_t n = a.rows();
        const auto colour = greedy_colouring(a.row_ptr(), a.col_idx(), n);
        std::int32_t colours = 0;
        for (const auto c : colour) colours = c + 1 > colours ? c + 1 : colours;
        start_.assign(static_cast<std::size_t>(colours) + 1, 0);
        for (const auto c : colour) ++start_[static_cast<std::size_t>(c) + 1];
        for (std::size_t c = 0; c + 1 < start_.size(); ++c) start_[c + 1] += start_[c];
        rows_.resize(static_cast<std::size_t>(n));
        auto next = start_;
        for (std::int64_t i = 0; i < n; ++i) rows_[static_cast<std::size_t>(next[colour[i]]++)] = static_cast<Index>(i);
        change_.resize(static_cast<std::size_t>(n));
    }

    /// Number of colours.
    std::int32_t colours() const { return static_cast<std::int32_t>(start_.size()) - 1; }
    /// Rows of colour c, ascending.
    const Index* colour_begin(std::int32_t c) const { return rows_.data() + start_[static_cast<std::size_t>(c)]; }
    /// One past the last row of colour c.
    const Index* colour_end(std::int32_t c) const { return rows_.data() + start_[static_cast<std::size_t>(c) + 1]; }

    /// One forward sweep in place, colour after colour, and, with params::symmetric, a backward
    /// one; returns Σ_i (x_i^new − x_i^old)², summed over both.
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        for (std::int32_t c = 0; c < colours(); ++c) relax_colour(a, b, x, c);
        Scalar change = total_change(a.rows());
        if (prm_.symmetric) change += sweep_backward(a, b, x);
        return change;
    }

    /// The colours in reverse order.
    Scalar sweep_backward(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        for (std::int32_t c = colours() - 1; c >= 0; --c) relax_colour(a, b, x, c);
        return total_change(a.rows());
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "mc-gs".
    static const char* name() { return "mc-gs"; }

private:
    void relax_colour(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x, std::int32_t c) const
    {
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        const std::int64_t lo = start_[static_cast<std::size_t>(c)], hi = start_[static_cast<std::size_t>(c) + 1];
#pragma omp parallel for schedule(static)
        for (std::int64_t k = lo; k < hi; ++k) {
            const auto i = rows_[static_cast<std::size_t>(k)];
            Scalar s = b[i];
            for (auto e = rp[i]; e < rp[i + 1]; ++e) s -= v[e] * x[ci[e]];
            const Scalar delta = s / v[d[i]];
            x[i] += delta;
            change_[i] = delta * delta;
        }
    }

    Scalar total_change(std::int64_t n) const
    {
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) { return change_[i]; });
    }

    params prm_{};
    std::vector<std::int64_t> start_;
    std::vector<Index> rows_;
    mutable std::vector<Scalar> change_;
};

} // namespace sphaml::smoother
