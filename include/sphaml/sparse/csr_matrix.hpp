#pragma once
/// \file
/// Compressed sparse row storage (Section 3.1: AA = values, JA = columns, IA = row
/// pointers, zero-based) with the diagonal index AD of Algorithm 1.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::sparse {

/// A square or rectangular CSR matrix with sorted, unique column indices per row.
///
/// Row pointers are 64-bit (nnz of a 4097² SPH matrix exceeds 2³¹ for κ > 1); column
/// indices are Index (32-bit by default, half the memory traffic of 64-bit).
/// For square matrices `diagonal()` holds, for each row, the position of a_ii in
/// `values()` — the paper's AD, stored as a position so a smoother reads and writes A.
/// \tparam Scalar  value type
/// \tparam Index   column index type
template <class Scalar = double, class Index = std::int32_t>
class csr_matrix {
public:
    /// Value type.
    using scalar_type = Scalar;
    /// Column index type.
    using index_type = Index;
    /// Row pointer (entry position) type, 64-bit.
    using offset_type = std::int64_t;

    csr_matrix() = default;

    /// Takes ownership of CSR arrays and checks them (see validate()).
    /// \throws invalid_matrix when the arrays break the CSR contract
    csr_matrix(Index rows, Index cols, std::vector<offset_type> row_ptr, std::vector<Index> col_idx,
               std::vector<Scalar> values, bool require_diagonal = true)
        : rows_(rows), cols_(cols), row_ptr_(std::move(row_ptr)), col_(std::move(col_idx)), val_(std::move(values))
    {
        validate(require_diagonal);
    }

    /// Number of rows.
    Index rows() const { return rows_; }
    /// Number of columns.
    Index cols() const { return cols_; }
    /// Number of stored entries.
    offset_type nonzeros() const { return row_ptr_.empty() ? 0 : row_ptr_.back(); }
    /// Whether diagonal() holds the position of every a_ii (always true for zero rows).
    bool has_diagonal_index() const { return !diag_.empty() || rows_ == 0; }

    /// IA: rows + 1 row pointers; row i is the entries [row_ptr()[i], row_ptr()[i+1]).
    const std::vector<offset_type>& row_ptr() const { return row_ptr_; }
    /// JA: the column of each stored entry, increasing within a row.
    const std::vector<Index>& col_idx() const { return col_; }
    /// AA: the value of each stored entry.
    const std::vector<Scalar>& values() const { return val_; }
    /// AA, writable in place: the values may change, the sparsity pattern cannot.
    std::vector<Scalar>& values() { return val_; }
    /// AD: position of a_ii in values() for each row.
    const std::vector<offset_type>& diagonal() const { return diag_; }

    /// Hands the pattern over (row pointers, columns) and leaves the matrix empty: for its copy
    /// in another scalar, which then needs no second pattern (precision_cast of an rvalue).
    std::pair<std::vector<offset_type>, std::vector<Index>> release_pattern() &&
    {
        auto pattern = std::make_pair(std::move(row_ptr_), std::move(col_));
        *this = csr_matrix();
        return pattern;
    }
    /// a_ii through the diagonal index (has_diagonal_index() must hold).
    Scalar diagonal_value(Index i) const { return val_[static_cast<std::size_t>(diag_[static_cast<std::size_t>(i)])]; }

    /// Value a_ij, zero when not stored (binary search in the sorted row).
    Scalar coeff(Index i, Index j) const
    {
        offset_type lo = row_ptr_[static_cast<std::size_t>(i)], hi = row_ptr_[static_cast<std::size_t>(i) + 1];
        while (lo < hi) {
            const offset_type mid = lo + (hi - lo) / 2;
            const Index c = col_[static_cast<std::size_t>(mid)];
            if (c == j) return val_[static_cast<std::size_t>(mid)];
            if (c < j) lo = mid + 1; else hi = mid;
        }
        return Scalar(0);
    }

    /// Degree of sparsity (Table 5): percentage of zero entries of the full matrix.
    double sparsity_percent() const
    {
        const double full = static_cast<double>(rows_) * static_cast<double>(cols_);
        return full == 0.0 ? 0.0 : 100.0 * (1.0 - static_cast<double>(nonzeros()) / full);
    }

    /// Checks shape, row pointers, sorted unique in-range columns and finite values; for a
    /// square matrix with require_diagonal, that every a_ii is stored and non-zero, and
    /// builds the diagonal index.
    /// \throws invalid_matrix naming the first offending row / entry
    void validate(bool require_diagonal = true)
    {
        auto fail = [](const std::string& what) { throw invalid_matrix("csr_matrix: " + what); };
        if (rows_ < 0 || cols_ < 0)
            fail("shape " + std::to_string(rows_) + " x " + std::to_string(cols_) + ", expected non-negative sizes");
        if (row_ptr_.size() != static_cast<std::size_t>(rows_) + 1)
            fail("row_ptr has " + std::to_string(row_ptr_.size()) + " entries, expected rows + 1 = " +
                 std::to_string(static_cast<std::size_t>(rows_) + 1));
        if (row_ptr_.front() != 0) fail("row_ptr[0] = " + std::to_string(row_ptr_.front()) + ", expected 0");
        if (static_cast<std::size_t>(row_ptr_.back()) != col_.size() || col_.size() != val_.size())
            fail("row_ptr[rows] = " + std::to_string(row_ptr_.back()) + " but " + std::to_string(col_.size()) +
                 " column indices and " + std::to_string(val_.size()) + " values, expected all equal");
        const bool square = rows_ == cols_;
        if (require_diagonal && !square)
            fail("shape " + std::to_string(rows_) + " x " + std::to_string(cols_) + ", expected a square matrix");
        diag_.assign(square ? static_cast<std::size_t>(rows_) : 0, -1);
        for (Index i = 0; i < rows_; ++i) {
            const offset_type b = row_ptr_[static_cast<std::size_t>(i)], e = row_ptr_[static_cast<std::size_t>(i) + 1];
            if (e < b)
                fail("row_ptr decreases at row " + std::to_string(i) + " (" + std::to_string(b) + " > " +
                     std::to_string(e) + "), expected non-decreasing row pointers");
            // Checked before the row is read: a pointer past nnz would index beyond col_ and val_.
            if (e > row_ptr_.back())
                fail("row_ptr[" + std::to_string(static_cast<std::int64_t>(i) + 1) + "] = " + std::to_string(e) +
                     " exceeds row_ptr[rows] = " + std::to_string(row_ptr_.back()) +
                     ", expected row pointers <= the number of entries");
            for (offset_type k = b; k < e; ++k) {
                const Index c = col_[static_cast<std::size_t>(k)];
                if (c < 0 || c >= cols_)
                    fail("row " + std::to_string(i) + " has column " + std::to_string(c) + ", expected 0 <= column < " +
                         std::to_string(cols_));
                if (k > b && c <= col_[static_cast<std::size_t>(k) - 1])
                    fail("row " + std::to_string(i) + " has column " + std::to_string(c) + " after column " +
                         std::to_string(col_[static_cast<std::size_t>(k) - 1]) +
                         (c == col_[static_cast<std::size_t>(k) - 1] ? " (duplicate)" : " (unsorted)") +
                         ", expected strictly increasing columns");
                if (!math::isfinite(val_[static_cast<std::size_t>(k)]))
                    fail("entry (" + std::to_string(i) + ", " + std::to_string(c) + ") = " +
                         to_text(val_[static_cast<std::size_t>(k)]) + ", expected a finite value");
                if (square && c == i) diag_[static_cast<std::size_t>(i)] = k;
            }
            if (require_diagonal) {
                if (diag_[static_cast<std::size_t>(i)] < 0)
                    fail("row " + std::to_string(i) + " has no diagonal entry, expected a stored a_ii");
                if (val_[static_cast<std::size_t>(diag_[static_cast<std::size_t>(i)])] == Scalar(0))
                    fail("diagonal a_ii of row " + std::to_string(i) + " is zero, expected a non-zero diagonal");
            }
        }
        if (!require_diagonal) {
            for (auto d : diag_)
                if (d < 0) { diag_.clear(); break; }
        }
    }

    /// Checks only what the hot paths need (sizes) — for matrices built by sphaml itself,
    /// whose construction guarantees sorted unique columns. The diagonal index is taken from
    /// `diag` or, when that is empty and the matrix square, located (and left empty when a
    /// row has no diagonal entry).
    static csr_matrix from_trusted(Index rows, Index cols, std::vector<offset_type> row_ptr, std::vector<Index> col_idx,
                                   std::vector<Scalar> values, std::vector<offset_type> diag = {})
    {
        csr_matrix m;
        m.rows_ = rows;
        m.cols_ = cols;
        m.row_ptr_ = std::move(row_ptr);
        m.col_ = std::move(col_idx);
        m.val_ = std::move(values);
        m.diag_ = std::move(diag);
        if (m.row_ptr_.size() != static_cast<std::size_t>(rows) + 1 || m.col_.size() != m.val_.size() ||
            static_cast<std::size_t>(m.row_ptr_.back()) != m.col_.size())
            throw invalid_matrix("csr_matrix::from_trusted: inconsistent array sizes");
        if (m.diag_.empty() && rows == cols) m.locate_diagonal();
        return m;
    }

private:
    void locate_diagonal()
    {
        diag_.assign(static_cast<std::size_t>(rows_), -1);
        for (std::int64_t i = 0; i < rows_; ++i)
            for (auto k = row_ptr_[i]; k < row_ptr_[i + 1]; ++k)
                if (col_[k] == i) diag_[i] = k;
        for (auto d : diag_)
            if (d < 0) {
                diag_.clear();
                return;
            }
    }

    Index rows_ = 0, cols_ = 0;
    std::vector<offset_type> row_ptr_{0};
    std::vector<Index> col_;
    std::vector<Scalar> val_;
    std::vector<offset_type> diag_;
};

/// Algorithm 1: CSR (+ AD) of a dense row-major matrix, keeping the non-zero entries.
/// \throws invalid_matrix when the size of `dense` is not rows·cols or the CSR is invalid
template <class Scalar = double, class Index = std::int32_t>
csr_matrix<Scalar, Index> from_dense(Index rows, Index cols, const std::vector<Scalar>& dense,
                                     bool require_diagonal = true)
{
    if (rows < 0 || cols < 0 || dense.size() != static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols))
        throw invalid_matrix("from_dense: " + std::to_string(dense.size()) + " values for a " + std::to_string(rows) +
                             " x " + std::to_string(cols) + " matrix");
    std::vector<std::int64_t> row_ptr{0};
    std::vector<Index> col;
    std::vector<Scalar> val;
    for (Index i = 0; i < rows; ++i) {
        for (Index j = 0; j < cols; ++j) {
            const Scalar a = dense[static_cast<std::size_t>(i) * static_cast<std::size_t>(cols) + static_cast<std::size_t>(j)];
            if (a != Scalar(0)) {
                col.push_back(j);
                val.push_back(a);
            }
        }
        row_ptr.push_back(static_cast<std::int64_t>(col.size()));
    }
    return csr_matrix<Scalar, Index>(rows, cols, std::move(row_ptr), std::move(col), std::move(val), require_diagonal);
}

/// Refuses `a` unless it has `old`'s sparsity pattern (size, row lengths, columns): what a
/// refresh of a hierarchy or solver built on `old` needs. `who` prefixes the message.
/// \throws invalid_matrix naming the first difference
template <class Scalar, class Index>
void require_same_pattern(const csr_matrix<Scalar, Index>& a, const csr_matrix<Scalar, Index>& old,
                          const std::string& who)
{
    if (a.rows() != old.rows() || a.cols() != old.cols() || a.nonzeros() != old.nonzeros())
        throw invalid_matrix(who + ": the new matrix is " + std::to_string(a.rows()) + " x " + std::to_string(a.cols()) +
                             " with " + std::to_string(a.nonzeros()) + " entries, the old one " +
                             std::to_string(old.rows()) + " x " + std::to_string(old.cols()) + " with " +
                             std::to_string(old.nonzeros()) + ": a refresh needs the same sparsity pattern");
    for (Index i = 0; i < a.rows(); ++i)
        if (a.row_ptr()[static_cast<std::size_t>(i) + 1] != old.row_ptr()[static_cast<std::size_t>(i) + 1])
            throw invalid_matrix(who + ": row " + std::to_string(i) + " has another number of entries than the old "
                                 "matrix: a refresh needs the same sparsity pattern");
    for (std::size_t k = 0; k < a.col_idx().size(); ++k)
        if (a.col_idx()[k] != old.col_idx()[k])
            throw invalid_matrix(who + ": entry " + std::to_string(k) + " is in column " +
                                 std::to_string(a.col_idx()[k]) + ", the old matrix's in column " +
                                 std::to_string(old.col_idx()[k]) + ": a refresh needs the same sparsity pattern");
}

} // namespace sphaml::sparse
