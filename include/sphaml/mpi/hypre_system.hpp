#pragma once
/// \file
/// A rank's rows of a slab_system handed to hypre as an IJ matrix and IJ vectors (ParCSR).

#include <mpi.h>

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_mv.h>

#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "collective.hpp"
#include "slab_assembly.hpp"

namespace sphaml::mpi {

/// \throws hypre_error naming `call` when a hypre call returned a non-zero error code
inline void hypre_check(HYPRE_Int code, const char* call)
{
    if (code == 0) return;
    HYPRE_ClearAllErrors();
    throw hypre_error(std::string("hypre: ") + call + " returned error code " + std::to_string(code));
}

/// The distributed system A ψ = b in hypre's IJ / ParCSR form: this rank's rows with their
/// global column numbers, b over the same rows, and a solution vector (zero to start with).
/// Construct and destroy it on every rank of the communicator at once (hypre's calls are
/// collective).
class hypre_system {
public:
    /// \throws invalid_parameter when the global numbers do not fit HYPRE_BigInt
    /// \throws hypre_error when a hypre call fails
    template <int Dim, class Scalar, class Index>
    hypre_system(MPI_Comm comm, const slab_system<Dim, Scalar, Index>& s)
        : comm_(comm), first_(s.slab.first_row), rows_(s.slab.owned_rows())
    {
        if (s.slab.global_rows > static_cast<std::int64_t>(std::numeric_limits<HYPRE_BigInt>::max()))
            throw invalid_parameter("hypre_system: " + std::to_string(s.slab.global_rows) +
                                    " global rows do not fit hypre's HYPRE_BigInt (max " +
                                    std::to_string(std::numeric_limits<HYPRE_BigInt>::max()) + ")");
        const auto& a = s.local.matrix;
        const auto n = static_cast<std::size_t>(rows_);
        std::vector<HYPRE_Int> sizes(n), diag_sizes(n), offd_sizes(n);
        std::vector<HYPRE_BigInt> cols;
        std::vector<double> vals;
        cols.reserve(static_cast<std::size_t>(a.row_ptr()[s.owned_end] - a.row_ptr()[s.owned_begin]));
        vals.reserve(cols.capacity());
        for (std::size_t r = 0; r < n; ++r) {
            const auto u = static_cast<Index>(static_cast<std::int64_t>(s.owned_begin) + static_cast<std::int64_t>(r));
            HYPRE_Int in_diag = 0, count = 0;
            for (auto p = a.row_ptr()[u]; p < a.row_ptr()[u + 1]; ++p, ++count) {
                const std::int64_t c = s.global_index(a.col_idx()[p]);
                in_diag += (c >= s.slab.first_row && c < s.slab.end_row) ? 1 : 0;
                cols.push_back(static_cast<HYPRE_BigInt>(c));
                vals.push_back(static_cast<double>(a.values()[p]));
            }
            sizes[r] = count;
            diag_sizes[r] = in_diag;
            offd_sizes[r] = count - in_diag;
        }
        row_ids_.resize(n);
        std::iota(row_ids_.begin(), row_ids_.end(), static_cast<HYPRE_BigInt>(first_));
        const auto lo = static_cast<HYPRE_BigInt>(first_), hi = static_cast<HYPRE_BigInt>(first_ + rows_ - 1);
        hypre_check(HYPRE_IJMatrixCreate(comm_, lo, hi, lo, hi, &ij_a_), "IJMatrixCreate");
        hypre_check(HYPRE_IJMatrixSetObjectType(ij_a_, HYPRE_PARCSR), "IJMatrixSetObjectType");
        hypre_check(HYPRE_IJMatrixSetDiagOffdSizes(ij_a_, diag_sizes.data(), offd_sizes.data()),
                    "IJMatrixSetDiagOffdSizes");
        hypre_check(HYPRE_IJMatrixInitialize(ij_a_), "IJMatrixInitialize");
        hypre_check(HYPRE_IJMatrixSetValues(ij_a_, static_cast<HYPRE_Int>(n), sizes.data(), row_ids_.data(),
                                            cols.data(), vals.data()),
                    "IJMatrixSetValues");
        hypre_check(HYPRE_IJMatrixAssemble(ij_a_), "IJMatrixAssemble");
        void* obj = nullptr;
        hypre_check(HYPRE_IJMatrixGetObject(ij_a_, &obj), "IJMatrixGetObject");
        a_ = static_cast<HYPRE_ParCSRMatrix>(obj);

        std::vector<double> b(n), zero(n, 0.0);
        for (std::size_t r = 0; r < n; ++r)
            b[r] = static_cast<double>(s.local.rhs[static_cast<std::size_t>(s.owned_begin) + r]);
        b_ = make_vector(b.data(), ij_b_);
        x_ = make_vector(zero.data(), ij_x_);
        r_ = make_vector(zero.data(), ij_r_);
    }
    hypre_system(const hypre_system&) = delete;
    hypre_system& operator=(const hypre_system&) = delete;
    ~hypre_system()
    {
        if (ij_r_) HYPRE_IJVectorDestroy(ij_r_);
        if (ij_x_) HYPRE_IJVectorDestroy(ij_x_);
        if (ij_b_) HYPRE_IJVectorDestroy(ij_b_);
        if (ij_a_) HYPRE_IJMatrixDestroy(ij_a_);
    }

    /// The communicator, and hypre's ParCSR matrix, right-hand side and solution vector.
    ///@{
    MPI_Comm comm() const { return comm_; }
    HYPRE_ParCSRMatrix matrix() const { return a_; }
    HYPRE_ParVector rhs() const { return b_; }
    HYPRE_ParVector solution() const { return x_; }
    ///@}
    /// This rank's first global row and its number of rows.
    ///@{
    std::int64_t first_row() const { return first_; }
    std::int64_t rows() const { return rows_; }
    ///@}

    /// The solution's values on this rank's rows.
    std::vector<double> solution_values() const
    {
        std::vector<double> x(static_cast<std::size_t>(rows_));
        hypre_check(HYPRE_IJVectorGetValues(ij_x_, static_cast<HYPRE_Int>(rows_), row_ids_.data(), x.data()),
                    "IJVectorGetValues");
        return x;
    }

    /// ‖b − A x‖ / ‖b‖ of the current solution, computed here (collective).
    double relative_residual() const
    {
        hypre_check(HYPRE_ParVectorCopy(b_, r_), "ParVectorCopy");
        hypre_check(HYPRE_ParCSRMatrixMatvec(-1.0, a_, x_, 1.0, r_), "ParCSRMatrixMatvec");
        double rr = 0.0, bb = 0.0;
        hypre_check(HYPRE_ParVectorInnerProd(r_, r_, &rr), "ParVectorInnerProd");
        hypre_check(HYPRE_ParVectorInnerProd(b_, b_, &bb), "ParVectorInnerProd");
        return bb > 0.0 ? std::sqrt(rr / bb) : std::sqrt(rr);
    }

private:
    HYPRE_ParVector make_vector(const double* values, HYPRE_IJVector& ij)
    {
        const auto lo = static_cast<HYPRE_BigInt>(first_), hi = static_cast<HYPRE_BigInt>(first_ + rows_ - 1);
        hypre_check(HYPRE_IJVectorCreate(comm_, lo, hi, &ij), "IJVectorCreate");
        hypre_check(HYPRE_IJVectorSetObjectType(ij, HYPRE_PARCSR), "IJVectorSetObjectType");
        hypre_check(HYPRE_IJVectorInitialize(ij), "IJVectorInitialize");
        hypre_check(HYPRE_IJVectorSetValues(ij, static_cast<HYPRE_Int>(rows_), row_ids_.data(), values),
                    "IJVectorSetValues");
        hypre_check(HYPRE_IJVectorAssemble(ij), "IJVectorAssemble");
        void* obj = nullptr;
        hypre_check(HYPRE_IJVectorGetObject(ij, &obj), "IJVectorGetObject");
        return static_cast<HYPRE_ParVector>(obj);
    }

    MPI_Comm comm_;
    std::int64_t first_ = 0, rows_ = 0;
    std::vector<HYPRE_BigInt> row_ids_;
    HYPRE_IJMatrix ij_a_ = nullptr;
    HYPRE_IJVector ij_b_ = nullptr, ij_x_ = nullptr, ij_r_ = nullptr;
    HYPRE_ParCSRMatrix a_ = nullptr;
    HYPRE_ParVector b_ = nullptr, x_ = nullptr, r_ = nullptr;
};

} // namespace sphaml::mpi
