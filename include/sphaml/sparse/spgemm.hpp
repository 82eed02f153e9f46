#pragma once
/// \file
/// Sparse matrix products: C = A·B, and the fused triple product C = R·A·P of the Galerkin
/// coarse operator. Both are row-parallel in one pass: each thread's rows are computed into
/// buffers of their own and joined (see build_rows), so there is no symbolic pass that
/// repeats the products to count them. Each output row is accumulated in the order of the
/// input rows and then sorted by column, so C is bit-identical at any thread count.

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/prefault.hpp"
#include "csr_matrix.hpp"

namespace sphaml::sparse {

namespace detail {

/// A dense accumulator for one sparse row: one indirection per product instead of a lookup
/// into a (column, value) list, and no branch on whether a column is new (which of them is
/// new is data-dependent and mispredicted often): every product is added to value[c], zero
/// until the column is first met, and c is written behind the list of columns, whose length
/// grows only when c is new. take(c) reads a value and resets it to zero for the next row.
/// The list keeps the order of first appearance; make_room(k) before k adds keeps the slot
/// behind it allocated (a check per input row, not per product).
template <class Scalar, class Index>
struct row_accumulator {
    explicit row_accumulator(std::int64_t width)
        : marker(static_cast<std::size_t>(width), -1), value(static_cast<std::size_t>(width), Scalar(0)), column(64)
    {
    }
    void make_room(std::int64_t adds)
    {
        const std::size_t need = count + static_cast<std::size_t>(adds) + 1;
        if (need > column.size()) column.resize(std::max(need, 2 * column.size()));
    }
    void start(std::int64_t row)
    {
        current = static_cast<Index>(row);
        count = 0;
    }
    void add(Index c, Scalar v)
    {
        column[count] = c;
        count += marker[c] != current;
        marker[c] = current;
        value[c] += v;
    }
    const Index* begin() const { return column.data(); }
    const Index* end() const { return column.data() + count; }
    Index* begin() { return column.data(); }
    Index* end() { return column.data() + count; }
    Scalar take(Index c)
    {
        const Scalar x = value[c];
        value[c] = Scalar(0);
        return x;
    }
    std::vector<Index> marker; // the row that last met each column (rows fit Index: they are a matrix's)
    std::vector<Scalar> value;
    std::vector<Index> column;
    std::size_t count = 0;
    Index current = -1;
};

/// A CSR matrix of `rows` × `cols` whose row i is produced by `make_row(i, sink)`, one call
/// per row, each thread with its own `Workspace` from `make_workspace()`. `make_row` appends
/// the row's sorted (column, value) pairs through sink.push(c, v).
///
/// Each thread computes a contiguous range of rows into buffers of its own, reserved from the
/// length of its first rows. Thread 0's buffers, reserved for the whole matrix, become the
/// result and the other threads' rows are copied behind them: at one thread nothing is copied,
/// and at T threads (T−1)/T of the output is written twice instead of all of it (first-touch
/// page faults of fresh memory are a large part of the setup at 16.8 M unknowns).
template <class Scalar, class Index, class MakeWorkspace, class MakeRow>
csr_matrix<Scalar, Index> build_rows(std::int64_t rows, std::int64_t cols, MakeWorkspace make_workspace,
                                     MakeRow make_row)
{
    struct buffer {
        std::vector<Index> col;
        std::vector<Scalar> value;
        void push(Index c, Scalar v)
        {
            col.push_back(c);
            value.push_back(v);
        }
    };
    const int requested = rows < 512 ? 1 : omp_get_max_threads();
    std::vector<buffer> out(static_cast<std::size_t>(requested));
    auto rp = sphaml::detail::prefaulted_vector<std::int64_t>(static_cast<std::size_t>(rows) + 1);
    int team = 1;
    auto first_row = [&](std::int64_t t) { return rows * t / team; };
#pragma omp parallel num_threads(requested)
    {
#pragma omp single
        team = omp_get_num_threads();
        // (the implicit barrier of single publishes team)
        const int t = omp_get_thread_num();
        const std::int64_t lo = first_row(t), hi = first_row(t + 1);
        auto workspace = make_workspace();
        buffer& b = out[static_cast<std::size_t>(t)];
        auto compute = [&](std::int64_t from, std::int64_t to) {
            for (std::int64_t i = from; i < to; ++i) {
                const auto before = static_cast<std::int64_t>(b.col.size());
                make_row(workspace, i, b);
                rp[i + 1] = static_cast<std::int64_t>(b.col.size()) - before;
            }
        };
        const std::int64_t sample = std::min<std::int64_t>(hi - lo, 256);
        compute(lo, lo + sample);
        if (sample > 0) { // reserve a quarter more than the first rows predict (address space only)
            const double per_row = static_cast<double>(b.col.size()) / static_cast<double>(sample);
            const auto want = static_cast<std::size_t>(1.25 * per_row * static_cast<double>(t == 0 ? rows : hi - lo)) + 64;
            b.col.reserve(want);
            b.value.reserve(want);
        }
        compute(lo + sample, hi);
    }
    for (std::int64_t i = 0; i < rows; ++i) rp[i + 1] += rp[i];
    std::vector<Index> ci = std::move(out[0].col);
    std::vector<Scalar> v = std::move(out[0].value);
    sphaml::detail::resize_prefaulted(ci, static_cast<std::size_t>(rp[rows]));
    sphaml::detail::resize_prefaulted(v, ci.size());
#pragma omp parallel for schedule(static, 1) num_threads(team)
    for (int t = 1; t < team; ++t) {
        buffer& in = out[static_cast<std::size_t>(t)];
        std::copy(in.col.begin(), in.col.end(), ci.begin() + rp[first_row(t)]);
        std::copy(in.value.begin(), in.value.end(), v.begin() + rp[first_row(t)]);
        in = buffer{}; // give the buffer back now
    }
    return csr_matrix<Scalar, Index>::from_trusted(static_cast<Index>(rows), static_cast<Index>(cols), std::move(rp),
                                                   std::move(ci), std::move(v));
}

template <class Scalar, class Index>
void check_chain(const char* what, const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& b)
{
    if (a.cols() != b.rows())
        throw invalid_matrix(std::string(what) + ": shapes " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + " and " + std::to_string(b.rows()) + " x " +
                             std::to_string(b.cols()) + " do not chain");
}

/// Appends the accumulated row to `out` in column order.
template <class Scalar, class Index, class Sink>
void emit_sorted(row_accumulator<Scalar, Index>& acc, Sink& out)
{
    std::sort(acc.begin(), acc.end());
    for (const auto c : acc) out.push(c, acc.take(c));
}

} // namespace detail

/// C = A·B with sorted rows.
template <class Scalar, class Index>
csr_matrix<Scalar, Index> spgemm(const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& b)
{
    detail::check_chain("spgemm", a, b);
    using accumulator = detail::row_accumulator<Scalar, Index>;
    return detail::build_rows<Scalar, Index>(
        a.rows(), b.cols(), [&] { return accumulator(b.cols()); },
        [&](accumulator& acc, std::int64_t i, auto& out) {
            acc.start(i);
            for (auto ka = a.row_ptr()[i]; ka < a.row_ptr()[i + 1]; ++ka) {
                const auto r = a.col_idx()[ka];
                const Scalar av = a.values()[ka];
                acc.make_room(b.row_ptr()[r + 1] - b.row_ptr()[r]);
                for (auto kb = b.row_ptr()[r]; kb < b.row_ptr()[r + 1]; ++kb)
                    acc.add(b.col_idx()[kb], av * b.values()[kb]);
            }
            detail::emit_sorted(acc, out);
        });
}

/// C = R·A·P, row by row: row i of R·A is accumulated (and stays in cache) and at once
/// multiplied by P, so the intermediate R·A — several times larger than C on the finest
/// level — is never stored. Same products in the same order as (R·A)·P with R·A's rows left
/// in order of first appearance.
template <class Scalar, class Index>
csr_matrix<Scalar, Index> triple_product(const csr_matrix<Scalar, Index>& r, const csr_matrix<Scalar, Index>& a,
                                         const csr_matrix<Scalar, Index>& p)
{
    detail::check_chain("triple_product", r, a);
    detail::check_chain("triple_product", a, p);
    using accumulator = detail::row_accumulator<Scalar, Index>;
    struct workspace {
        accumulator ra, rap;
    };
    return detail::build_rows<Scalar, Index>(
        r.rows(), p.cols(), [&] { return workspace{accumulator(a.cols()), accumulator(p.cols())}; },
        [&](workspace& w, std::int64_t i, auto& out) {
            w.ra.start(i);
            for (auto kr = r.row_ptr()[i]; kr < r.row_ptr()[i + 1]; ++kr) {
                const auto k = r.col_idx()[kr];
                const Scalar rv = r.values()[kr];
                w.ra.make_room(a.row_ptr()[k + 1] - a.row_ptr()[k]);
                for (auto ka = a.row_ptr()[k]; ka < a.row_ptr()[k + 1]; ++ka)
                    w.ra.add(a.col_idx()[ka], rv * a.values()[ka]);
            }
            w.rap.start(i);
            for (const auto j : w.ra) {
                const Scalar s = w.ra.take(j);
                w.rap.make_room(p.row_ptr()[j + 1] - p.row_ptr()[j]);
                for (auto kp = p.row_ptr()[j]; kp < p.row_ptr()[j + 1]; ++kp)
                    w.rap.add(p.col_idx()[kp], s * p.values()[kp]);
            }
            detail::emit_sorted(w.rap, out);
        });
}

} // namespace sphaml::sparse
