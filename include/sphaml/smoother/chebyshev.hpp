#pragma once
/// \file
/// Chebyshev polynomial smoother on D⁻¹A with λ_max estimated once per level.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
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
/// so it makes a symmetric cycle for CG. λ_max comes from a fixed number of Lanczos steps
/// from a fixed pseudo-random start vector, so the set-up is deterministic too;
/// the damped interval's upper end is that estimate times `upper_safety`, capped by the
/// Gershgorin bound max_i Σ_j |a_ij| / |a_ii|, which no eigenvalue of D⁻¹A exceeds.
template <class Scalar = double, class Index = std::int32_t>
class chebyshev {
public:
    /// Parameters of the Chebyshev smoother.
    struct params {
        /// Degree of the polynomial, 1 … 16: the residuals (SpMVs) a sweep computes.
        int degree = 2;
        double lower_ratio = 1.0 / 30.0; ///< lower end of the damped interval, as a fraction of λ_max
        double upper_safety = 1.1;       ///< the Lanczos estimate is a lower bound: widen it
        int lanczos_steps = 10;          ///< for the λ_max estimate
        /// \throws invalid_parameter when degree, lower_ratio, upper_safety or lanczos_steps is out
        ///         of its range
        void validate() const
        {
            if (degree < 1 || degree > 16)
                throw invalid_parameter("chebyshev: degree = " + std::to_string(degree) + ", expected 1 ... 16");
            if (!(lower_ratio > 0.0 && lower_ratio < 1.0))
                throw invalid_parameter("chebyshev: lower_ratio = " + to_text(lower_ratio) + ", expected 0 < r < 1");
            if (!(upper_safety >= 1.0 && upper_safety <= 4.0))
                throw invalid_parameter("chebyshev: upper_safety = " + to_text(upper_safety) +
                                        ", expected 1 <= s <= 4");
            if (lanczos_steps < 1 || lanczos_steps > 1000)
                throw invalid_parameter("chebyshev: lanczos_steps = " + std::to_string(lanczos_steps) +
                                        ", expected 1 ... 1000");
        }
    };
    /// The matrix type it smooths.
    using matrix = sparse::csr_matrix<Scalar, Index>;

    chebyshev() = default;
    /// Set-up for A: D⁻¹, the λ_max estimate and the damped interval.
    /// \throws invalid_parameter when prm is out of range
    /// \throws invalid_matrix when a diagonal entry is zero or not finite, or the λ_max estimate is
    ///         not positive and finite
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
        gershgorin_bound_ = gershgorin_bound(a);
        upper_ = std::min(lambda_max_ * prm_.upper_safety, gershgorin_bound_);
    }

    /// Estimated largest eigenvalue of D⁻¹A (before the safety factor).
    double lambda_max() const { return lambda_max_; }
    /// max_i Σ_j |a_ij| / |a_ii|: an upper bound of every |λ(D⁻¹A)|.
    double gershgorin() const { return gershgorin_bound_; }
    /// Upper end of the damped interval: min(λ_max · upper_safety, Gershgorin bound).
    double upper_bound() const { return upper_; }

    /// One sweep in place (the polynomial applied once); returns Σ_i (x_i^new − x_i^old)².
    Scalar sweep(const matrix& a, const std::vector<Scalar>& b, std::vector<Scalar>& x) const
    {
        const std::int64_t n = a.rows();
        const Scalar upper = static_cast<Scalar>(upper_);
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

    /// The parameters it was set up with.
    const params& parameters() const { return prm_; }
    /// Its short name in messages and tests: "chebyshev".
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

    /// λ_max of D⁻¹A by `lanczos_steps` Lanczos steps in the |D| inner product, where D⁻¹A
    /// is self-adjoint when A is symmetric: the largest Ritz value, which approaches λ_max from
    /// below much faster than power iteration does when the top of the spectrum is dense, as
    /// for a Laplacian (Np = 1024 disordered, finest level: 10 power iterations 1.33, 300
    /// power iterations 1.545, 10 Lanczos steps 1.418, which × 1.1 covers it; hypre's Chebyshev
    /// also uses a short CG-Lanczos run).
    double estimate_lambda_max(const matrix& a) const
    {
        const std::int64_t n = a.rows();
        if (n == 0) return 1.0;
        // A fixed pseudo-random start vector in [-1, 1): it has a component along every
        // eigenvector, the oscillatory top ones included, and is the same at any thread count.
        std::vector<Scalar>& v = d_;
        std::vector<Scalar>& w = r_;
        std::vector<Scalar>& previous = start_;
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            v[i] = pseudo_random(static_cast<std::uint64_t>(i));
            previous[i] = Scalar(0);
        }
        auto dot_d = [&](const std::vector<Scalar>& x, const std::vector<Scalar>& y) {
            return sparse::detail::deterministic_sum<Scalar>(
                n, [&](std::int64_t i) { return x[i] * y[i] / math::abs(inverse_diagonal_[i]); });
        };
        const Scalar norm0 = math::sqrt(dot_d(v, v));
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) v[i] /= norm0;
        std::vector<double> alpha, beta; // the Lanczos tridiagonal T: diagonal, off-diagonal
        Scalar beta_prev = Scalar(0);
        const int steps = static_cast<int>(std::min<std::int64_t>(prm_.lanczos_steps, n));
        for (int k = 0; k < steps; ++k) {
            sparse::spmv(a, v, w);
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) w[i] *= inverse_diagonal_[i];
            const Scalar alpha_k = dot_d(w, v);
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) w[i] -= alpha_k * v[i] + beta_prev * previous[i];
            const Scalar beta_k = math::sqrt(dot_d(w, w));
            alpha.push_back(static_cast<double>(alpha_k));
            if (!math::isfinite(alpha_k) || !math::isfinite(beta_k)) {
                alpha.back() = std::numeric_limits<double>::quiet_NaN();
                break;
            }
            // An invariant subspace was found: T's eigenvalues are exact ones.
            if (!(beta_k > Scalar(1e-12) * math::abs(alpha_k))) break;
            beta.push_back(static_cast<double>(beta_k));
#pragma omp parallel for schedule(static)
            for (std::int64_t i = 0; i < n; ++i) {
                previous[i] = v[i];
                v[i] = w[i] / beta_k;
            }
            beta_prev = beta_k;
        }
        beta.resize(alpha.size() - 1);
        const double lambda = largest_tridiagonal_eigenvalue(alpha, beta);
        if (!(lambda > 0.0) || !std::isfinite(lambda))
            throw invalid_matrix("chebyshev: estimated lambda_max(D^-1 A) = " + to_text(lambda) +
                                 ", expected a positive finite value (is D^-1 A positive definite?)");
        return lambda;
    }

    /// Largest eigenvalue of the symmetric tridiagonal matrix (diagonal d, off-diagonal e) by
    /// bisection on the Sturm count, inside T's Gershgorin interval.
    static double largest_tridiagonal_eigenvalue(const std::vector<double>& d, const std::vector<double>& e)
    {
        const std::size_t m = d.size();
        double lo = d[0], hi = d[0];
        for (std::size_t i = 0; i < m; ++i) {
            const double radius = (i > 0 ? std::abs(e[i - 1]) : 0.0) + (i + 1 < m ? std::abs(e[i]) : 0.0);
            lo = std::min(lo, d[i] - radius);
            hi = std::max(hi, d[i] + radius);
        }
        if (!std::isfinite(lo) || !std::isfinite(hi)) return std::numeric_limits<double>::quiet_NaN();
        // eigenvalues of T below x = sign changes of the LDLᵀ pivots of T − x I
        auto count_below = [&](double x) {
            std::size_t count = 0;
            double pivot = 1.0;
            for (std::size_t i = 0; i < m; ++i) {
                const double off = i > 0 ? e[i - 1] * e[i - 1] : 0.0;
                pivot = d[i] - x - (i > 0 ? off / pivot : 0.0);
                if (pivot == 0.0) pivot = -1e-300;
                if (pivot < 0.0) ++count;
            }
            return count;
        };
        for (int it = 0; it < 200 && hi - lo > 1e-14 * std::max(1.0, std::abs(hi)); ++it) {
            const double mid = 0.5 * (lo + hi);
            (count_below(mid) == m ? hi : lo) = mid;
        }
        return hi;
    }

    /// SplitMix64 of the index, mapped to [-1, 1): the same value at any thread count.
    static Scalar pseudo_random(std::uint64_t i)
    {
        std::uint64_t z = i + 0x9e3779b97f4a7c15ULL;
        z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
        z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
        z ^= z >> 31;
        return Scalar(static_cast<double>(z >> 11) * 0x1.0p-52 - 1.0);
    }

    double gershgorin_bound(const matrix& a) const
    {
        double bound = 0.0;
        for (std::int64_t i = 0; i < a.rows(); ++i) {
            Scalar row = Scalar(0);
            for (auto k = a.row_ptr()[i]; k < a.row_ptr()[i + 1]; ++k) row += math::abs(a.values()[k]);
            bound = std::max(bound, static_cast<double>(row * math::abs(inverse_diagonal_[i])));
        }
        return bound;
    }

    params prm_{};
    std::vector<Scalar> inverse_diagonal_;
    double lambda_max_ = 1.0;
    double gershgorin_bound_ = 1.0;
    double upper_ = 1.0;
    mutable std::vector<Scalar> r_, d_, start_;
};

} // namespace sphaml::smoother
