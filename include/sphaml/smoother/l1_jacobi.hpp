#pragma once
/// \file
/// ℓ1-Jacobi: x ← x + D_ℓ1⁻¹ (b − A x), d_i = a_ii + sign(a_ii) Σ_{j≠i} |a_ij|.

#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/vector_ops.hpp"

namespace sphaml::smoother {

/// The ℓ1 smoother of Baker, Falgout, Kolev and Yang (SISC 2011): Jacobi with each diagonal
/// enlarged by the off-diagonal row sum, which makes it convergent for every SPD matrix with
/// no weight to tune (damped Jacobi needs ω < 2/λ_max(D⁻¹A)). Every row reads only the
/// previous iterate, so the result is bit-identical at any thread count; it is symmetric, so
/// it also makes a symmetric cycle for CG.
template <class Scalar = double, class Index = std::int32_t>
class l1_jacobi {
public:
    /// ℓ1-Jacobi has no parameters.
    struct params {
        /// Nothing to check.
        void validate() const {}
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    l1_jacobi() = default;
    /// Set-up for A: the inverse ℓ1 diagonal.
    /// \throws invalid_matrix when an ℓ1 diagonal d_i is zero or not finite
    l1_jacobi(const matrix& a, params prm = {}) : prm_(prm), inverse_(static_cast<std::size_t>(a.rows()))
    {
        const auto& rp = a.row_ptr();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        const std::int64_t n = a.rows();
        std::int64_t bad = n; // the first row whose ℓ1 diagonal is zero or not finite
#pragma omp parallel for schedule(static) reduction(min : bad)
        for (std::int64_t i = 0; i < n; ++i) {
            const Scalar aii = v[d[i]];
            Scalar off = Scalar(0);
            for (auto k = rp[i]; k < rp[i + 1]; ++k)
                if (k != d[i]) off += math::abs(v[k]);
            const Scalar di = aii > Scalar(0) ? aii + off : aii - off;
            if (!(di != Scalar(0)) || !math::isfinite(di)) bad = i < bad ? i : bad;
            else inverse_[i] = Scalar(1) / di;
        }
        if (bad < n)
            throw invalid_matrix("l1_jacobi: row " + std::to_string(bad) + " has diagonal " +
                                 to_text(v[d[bad]]) + ", expected a finite non-zero diagonal");
    }

    /// One sweep in place, x ← x + D_ℓ1⁻¹ (b − A x); returns Σ_i (x_i^new − x_i^old)².
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const std::int64_t n = a.rows();
        update_.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            Scalar s = b[i];
            for (auto k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * x[ci[k]];
            update_[i] = s * inverse_[i];
        }
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) x[i] += update_[i];
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) { return update_[i] * update_[i]; });
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "l1-jacobi".
    static const char* name() { return "l1-jacobi"; }

private:
    params prm_{};
    std::vector<Scalar> inverse_;
    mutable std::vector<Scalar> update_;
};

} // namespace sphaml::smoother
