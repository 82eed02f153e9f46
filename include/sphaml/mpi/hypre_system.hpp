#pragma once
/// \file
/// A rank's rows of a distributed part (a lattice slab or a partitioned layout) handed to hypre
/// as a ParCSR matrix and IJ vectors.

#include <mpi.h>

#include <HYPRE.h>
#include <HYPRE_IJ_mv.h>
#include <HYPRE_parcsr_mv.h>
#include <_hypre_parcsr_mv.h> // hypre_ParCSRMatrix, filled directly

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <type_traits>
#include <vector>

#include "collective.hpp"
#include "partitioned_assembly.hpp"
#include "slab_assembly.hpp"

namespace sphaml::mpi {

/// \throws hypre_failure naming `call` when a hypre call returned a non-zero error code
inline void hypre_check(HYPRE_Int code, const char* call)
{
    if (code == 0) return;
    HYPRE_ClearAllErrors();
    throw hypre_failure(std::string("hypre: ") + call + " returned error code " + std::to_string(code));
}

/// The distributed system A ψ = b in hypre's ParCSR form: this rank's rows with their
/// global column numbers, b over the same rows, and a solution vector (zero to start with).
/// Construct and destroy it on every rank of the communicator at once (hypre's calls are
/// collective).
class hypre_system {
public:
    /// A distributed part (slab_system or partitioned_system): its rows, their local unknowns
    /// and the global number of every local unknown.
    /// \throws invalid_parameter when the global numbers do not fit HYPRE_BigInt
    /// \throws hypre_failure when a hypre call fails
    template <class Part>
    hypre_system(MPI_Comm comm, const Part& s) : comm_(comm), first_(s.first_row()), rows_(s.owned_rows())
    {
        using Index = typename std::decay_t<decltype(s.local.matrix)>::index_type;
        if (s.global_rows() > static_cast<std::int64_t>(std::numeric_limits<HYPRE_BigInt>::max()))
            throw invalid_parameter("hypre_system: " + std::to_string(s.global_rows()) +
                                    " global rows do not fit hypre's HYPRE_BigInt (max " +
                                    std::to_string(std::numeric_limits<HYPRE_BigInt>::max()) + ")");
        const auto& a = s.local.matrix;
        const auto n = static_cast<std::size_t>(rows_);
        const std::int64_t end = first_ + rows_;
        auto row_of = [&](std::size_t r) -> Index { return s.owned_unknown(static_cast<std::int64_t>(r)); };
        // hypre's ParCSR form is filled directly: the rows' columns inside this rank's range go to
        // the diagonal block (local numbers, the diagonal entry first, as hypre's smoothers read
        // it), the others to the off-diagonal block (numbers into the sorted global columns
        // col_map_offd). HYPRE_IJMatrixSetValues would stage the rows once more and search each
        // row as it fills it: slower, and more memory at the peak (bench/reference/mpi/ compares
        // the two).
        std::vector<HYPRE_BigInt> offd_map;
        HYPRE_Int nnz_diag = 0, nnz_offd = 0;
        for (std::size_t r = 0; r < n; ++r)
            for (auto p = a.row_ptr()[row_of(r)]; p < a.row_ptr()[row_of(r) + 1]; ++p) {
                const std::int64_t c = s.global_index(a.col_idx()[p]);
                if (c >= first_ && c < end) {
                    ++nnz_diag;
                } else {
                    ++nnz_offd;
                    offd_map.push_back(static_cast<HYPRE_BigInt>(c));
                }
            }
        std::sort(offd_map.begin(), offd_map.end());
        offd_map.erase(std::unique(offd_map.begin(), offd_map.end()), offd_map.end());
        HYPRE_BigInt starts[2] = {static_cast<HYPRE_BigInt>(first_), static_cast<HYPRE_BigInt>(end)};
        const auto global = static_cast<HYPRE_BigInt>(s.global_rows());
        par_ = hypre_ParCSRMatrixCreate(comm_, global, global, starts, starts, static_cast<HYPRE_Int>(offd_map.size()),
                                        nnz_diag, nnz_offd);
        if (!par_) throw hypre_failure("hypre: hypre_ParCSRMatrixCreate returned no matrix");
        hypre_check(hypre_ParCSRMatrixInitialize(par_), "ParCSRMatrixInitialize");
        hypre_CSRMatrix* diag = hypre_ParCSRMatrixDiag(par_);
        hypre_CSRMatrix* offd = hypre_ParCSRMatrixOffd(par_);
        HYPRE_Int *di = hypre_CSRMatrixI(diag), *dj = hypre_CSRMatrixJ(diag);
        HYPRE_Int *oi = hypre_CSRMatrixI(offd), *oj = hypre_CSRMatrixJ(offd);
        HYPRE_Complex *dv = hypre_CSRMatrixData(diag), *ov = hypre_CSRMatrixData(offd);
        std::copy(offd_map.begin(), offd_map.end(), hypre_ParCSRMatrixColMapOffd(par_));
        HYPRE_Int dpos = 0, opos = 0;
        di[0] = 0;
        oi[0] = 0;
        for (std::size_t r = 0; r < n; ++r) {
            const auto u = row_of(r);
            const std::int64_t g = first_ + static_cast<std::int64_t>(r);
            dj[dpos] = static_cast<HYPRE_Int>(r); // the diagonal first
            dv[dpos++] = static_cast<HYPRE_Complex>(a.diagonal_value(u));
            for (auto p = a.row_ptr()[u]; p < a.row_ptr()[u + 1]; ++p) {
                const std::int64_t c = s.global_index(a.col_idx()[p]);
                const auto v = static_cast<HYPRE_Complex>(a.values()[p]);
                if (c == g) continue;
                if (c >= first_ && c < end) {
                    dj[dpos] = static_cast<HYPRE_Int>(c - first_);
                    dv[dpos++] = v;
                } else {
                    const auto at = std::lower_bound(offd_map.begin(), offd_map.end(), static_cast<HYPRE_BigInt>(c));
                    oj[opos] = static_cast<HYPRE_Int>(at - offd_map.begin());
                    ov[opos++] = v;
                }
            }
            di[r + 1] = dpos;
            oi[r + 1] = opos;
        }
        hypre_check(hypre_ParCSRMatrixSetNumNonzeros(par_), "ParCSRMatrixSetNumNonzeros");
        hypre_check(hypre_ParCSRMatrixSetDNumNonzeros(par_), "ParCSRMatrixSetDNumNonzeros");
        hypre_check(hypre_MatvecCommPkgCreate(par_), "MatvecCommPkgCreate");
        a_ = reinterpret_cast<HYPRE_ParCSRMatrix>(par_);

        row_ids_.resize(n);
        std::iota(row_ids_.begin(), row_ids_.end(), static_cast<HYPRE_BigInt>(first_));
        std::vector<double> b(n), zero(n, 0.0);
        for (std::size_t r = 0; r < n; ++r)
            b[r] = static_cast<double>(s.local.rhs[static_cast<std::size_t>(row_of(r))]);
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
        if (par_) hypre_ParCSRMatrixDestroy(par_);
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

    /// Sets the solution's values on this rank's rows (the initial guess of the next solve).
    /// \throws invalid_parameter when x has not one value per row
    void set_solution(const std::vector<double>& x)
    {
        if (x.size() != static_cast<std::size_t>(rows_))
            throw invalid_parameter("hypre_system::set_solution: " + std::to_string(x.size()) + " values for " +
                                    std::to_string(rows_) + " rows");
        hypre_check(HYPRE_IJVectorSetValues(ij_x_, static_cast<HYPRE_Int>(rows_), row_ids_.data(), x.data()),
                    "IJVectorSetValues");
        hypre_check(HYPRE_IJVectorAssemble(ij_x_), "IJVectorAssemble");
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
    hypre_ParCSRMatrix* par_ = nullptr;
    HYPRE_IJVector ij_b_ = nullptr, ij_x_ = nullptr, ij_r_ = nullptr;
    HYPRE_ParCSRMatrix a_ = nullptr;
    HYPRE_ParVector b_ = nullptr, x_ = nullptr, r_ = nullptr;
};

} // namespace sphaml::mpi
