#pragma once
/// \file
/// Chebyshev polynomial smoother on D⁻¹A with λ_max estimated once per level.

#include <cstdint>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../sparse/csr_matrix.hpp"
#include "../sparse/spmv.hpp"
#include "../sparse/vector_ops.hpp"

namespace sphaml::smoother {

/// One sweep applies the Chebyshev polynomial of `degree` that is smallest on
/// [λ_max·lower_ratio, λ_max·upper_safety] of the Jacobi-preconditioned operator D⁻¹A
/// (Saad, Iterative Methods, Alg. 12.1; Adams, Brezina, Hu and Tuminaro, JCP 2003). Only
/// SpMV and vector updates: parallel and bit-identical at any thread count, and symmetric,
/// so it makes a symmetric cycle for CG. λ_max comes from a fixed number of power
/// iterations from a fixed start vector, so the set-up is deterministic too.
template <class Scalar = double, class Index = std::int32_t>
class chebyshev {
public:
    struct params {
        int degree = 2;
        double lower_ratio = 1.0 / 30.0; ///< lower end of the damped interval, as a fraction of λ_max
        double upper_safety = 1.1;       ///< the power-iteration estimate is a lower bound: widen it
        int power_iterations = 10;
        void validate() const
        {
            if (degree < 1 || degree > 16)
                throw invalid_parameter("chebyshev: degree = " + std::to_string(degree) + ", expected 1 ... 16");
            if (!(lower_ratio > 0.0 && lower_ratio < 1.0))
                throw invalid_parameter("chebyshev: lower_ratio = " + to_text(lower_ratio) + ", expected 0 < r < 1");
            if (!(upper_safety >= 1.0 && upper_safety <= 4.0))
                throw invalid_parameter("chebyshev: upper_safety = " + to_text(upper_safety) +
                                        ", expected 1 <= s <= 4");
            if (power_iterations < 1 || power_iterations > 1000)
                throw invalid_parameter("chebyshev: power_iterations = " + std::to_string(power_iterations) +
                                        ", expected 1 ... 1000");
        }
    };
    using matrix = sparse::csr_matrix<Scalar, Index>;

    chebyshev() = default;
    chebyshev(const matrix& a, params prm = {}) : prm_(prm)
    {
        prm_.validate();
        const auto n = static_cast<std::size_t>(a.rows());
        inverse_diagonal_.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const Scalar aii = a.values()[a.diagonal()[i]];
            if (!(aii != Scalar(0)) || !math::isfinite(aii))
                throw invalid_matrix("chebyshev: diagonal of row " + std::to_string(i) + " is " + to_text(aii) +
                                     ", expected finite and non-zero");
            inverse_diagonal_[i] = Scalar(1) / aii;
        }
        r_.resize(n);
        d_.resize(n);
        start_.resize(n);
        lambda_max_ = estimate_lambda_max(a);
    }

    /// Estimated largest eigenvalue of D⁻¹A (before the safety factor).
    double lambda_max() const { return lambda_max_; }

    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const std::int64_t n = a.rows();
        const Scalar upper = static_cast<Scalar>(lambda_max_ * prm_.upper_safety);
        const Scalar lower = static_cast<Scalar>(lambda_max_ * prm_.lower_ratio);
        const Scalar theta = (upper + lower) / Scalar(2), delta = (upper - lower) / Scalar(2);
        const Scalar sigma = theta / delta;
        Scalar rho_old = Scalar(1) / sigma;
        start_ = x;
        preconditioned_residual(a, b, x);
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) d_[i] = r_[i] / theta;
        for (int k = 1;; ++k) {
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) x[i] += d_[i];
            if (k == prm_.degree) break;
            preconditioned_residual(a, b, x);
            const Scalar rho = Scalar(1) / (Scalar(2) * sigma - rho_old);
            const Scalar c1 = rho * rho_old, c2 = Scalar(2) * rho / delta;
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) d_[i] = c1 * d_[i] + c2 * r_[i];
            rho_old = rho;
        }
        return sparse::detail::deterministic_sum<Scalar>(n, [&](std::int64_t i) {
            const Scalar c = x[i] - start_[i];
            return c * c;
        });
    }

    const params& parameters() const { return prm_; }
    static const char* name() { return "chebyshev"; }

private:
    /// r ← D⁻¹ (b − A x)
    void preconditioned_residual(const matrix& a, const std::vector<Scalar>& b, const std::vector<Scalar>& x) const
    {
        sparse::residual(a, b, x, r_);
        const auto n = static_cast<std::int64_t>(r_.size());
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) r_[i] *= inverse_diagonal_[i];
    }

    double estimate_lambda_max(const matrix& a) const
    {
        const std::int64_t n = a.rows();
        if (n == 0) return 1.0;
        // A fixed start vector with no symmetry of the lattice, so that it is not orthogonal
        // to the top eigenvector of a regular problem.
        std::vector<Scalar>& v = d_;
        std::vector<Scalar>& w = r_;
        for (std::int64_t i = 0; i < n; ++i) v[i] = Scalar(1) + Scalar((i * 7919) % 101) / Scalar(101);
        double lambda = 0.0;
        for (int it = 0; it < prm_.power_iterations; ++it) {
            const Scalar norm = sparse::norm2(v);
            if (!(norm > Scalar(0))) break;
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) v[i] /= norm;
            sparse::spmv(a, v, w);
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) w[i] *= inverse_diagonal_[i];
            lambda = static_cast<double>(sparse::norm2(w)); // ‖D⁻¹A v‖ with ‖v‖ = 1 → |λ_max|
            std::swap(v, w);
        }
        lambda = lambda < 0.0 ? -lambda : lambda;
        if (!(lambda > 0.0) || !math::isfinite(lambda))
            throw invalid_matrix("chebyshev: estimated lambda_max(D^-1 A) = " + to_text(lambda) +
                                 ", expected a positive finite value (is D^-1 A positive definite?)");
        return lambda;
    }

    params prm_{};
    std::vector<Scalar> inverse_diagonal_;
    double lambda_max_ = 1.0;
    mutable std::vector<Scalar> r_, d_, start_;
};

} // namespace sphaml::smoother
