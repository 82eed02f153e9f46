#pragma once
/// \file
/// Damped (weighted) Jacobi: x ← x + ω D⁻¹ (b − A x).

#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/vector_ops.hpp"

namespace sphaml::smoother {

/// Parallel and deterministic (each row reads only the previous iterate). Symmetric, so it
/// also makes a symmetric cycle for CG. ω = 0.8 is a common choice for 2D Laplacians with
/// 9-to-25-point stencils; ω = 1 is plain Jacobi, which does not smooth the checkerboard mode.
template <class Scalar = double, class Index = std::int32_t>
class damped_jacobi {
public:
    /// Parameters of damped Jacobi.
    struct params {
        /// ω, the damping weight: 0 < ω ≤ 2.
        double omega = 0.8;
        /// \throws invalid_parameter when ω is out of range
        void validate() const
        {
            if (!(omega > 0.0 && omega <= 2.0))
                throw invalid_parameter("damped_jacobi: omega = " + to_text(omega) + ", expected 0 < omega <= 2");
        }
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    damped_jacobi() = default;
    /// Set-up for A: a work vector of its size.
    /// \throws invalid_parameter when ω is out of range
    damped_jacobi(const matrix& a, params prm = {}) : prm_(prm), update_(static_cast<std::size_t>(a.rows()))
    {
        prm_.validate();
    }

    /// One sweep in place, x ← x + ω D⁻¹ (b − A x); returns Σ_i (x_i^new − x_i^old)².
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const auto& d = a.diagonal();
        const std::int64_t n = a.rows();
        const Scalar omega = static_cast<Scalar>(prm_.omega);
        update_.resize(static_cast<std::size_t>(n));
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            Scalar s = b[i];
            for (auto k = rp[i]; k < rp[i + 1]; ++k) s -= v[k] * x[ci[k]];
            update_[i] = omega * s / v[d[i]];
        }
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) x[i] += update_[i];
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) { return update_[i] * update_[i]; });
    }

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "jacobi".
    static const char* name() { return "jacobi"; }

private:
    params prm_{};
    mutable std::vector<Scalar> update_;
};

} // namespace sphaml::smoother
