#pragma once
/// \file
/// A second-order least-squares (GFD / LSMPS type) Laplacian: exact for quadratics on any
/// particle layout with enough neighbours, no particle volumes needed.

#include <cmath>
#include <cstddef>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "quintic_spline.hpp"

namespace sphaml::sph {

/// For particle i with neighbours j, p_ij = (ξ, η, ξ²/2, ξη, η²/2) with (ξ, η) = (x_j − x_i)/h,
/// M_i = Σ_j W_ij p_ij p_ijᵀ, c_i = M_i⁻¹ (0, 0, 1, 0, 1) and
///   L_i ψ = Σ_j c_ij (ψ_j − ψ_i),   c_ij = W_ij (c_iᵀ p_ij) / h².
/// For a quadratic q, ψ_j − ψ_i = p_ijᵀ g with g = (h q_x, h q_y, h² q_xx, h² q_xy, h² q_yy), so
/// Σ_j W_ij (c_iᵀ p_ij)(p_ijᵀ g) = c_iᵀ M_i g = h² ∇²q: exact. The matrix is not symmetric
/// and only nearly an M-matrix (a few small positive off-diagonals under strong disorder).
/// M_i is factored by a 5×5 Cholesky; a pivot below `pivot_tolerance` × the largest diagonal
/// (too few or collinear neighbours) is reported with the particle index, never inverted.
template <class Kernel = quintic_spline<2, double>>
struct least_squares_laplacian {
    using kernel_type = Kernel;
    using scalar_type = typename Kernel::scalar_type;
    using Scalar = scalar_type;

    struct params {
        double kappa = 1.0;              ///< h = κ Δx
        double pivot_tolerance = 1e-10;  ///< relative pivot below which M_i counts as singular

        void validate() const
        {
            if (!(kappa > 0.0) || !math::isfinite(kappa))
                throw invalid_parameter("least_squares_laplacian: kappa = " + to_text(kappa) +
                                        ", expected a positive finite smoothing-length factor");
            if (!(pivot_tolerance > 0.0 && pivot_tolerance < 1.0))
                throw invalid_parameter("least_squares_laplacian: pivot_tolerance = " + to_text(pivot_tolerance) +
                                        ", expected 0 < pivot_tolerance < 1");
        }
    };

    least_squares_laplacian() = default;
    explicit least_squares_laplacian(params prm) : prm_(prm) { prm_.validate(); }

    const params& parameters() const { return prm_; }
    std::string name() const { return "lsq2"; }

    void prepare(Scalar spacing)
    {
        prm_.validate();
        h_ = static_cast<Scalar>(prm_.kappa) * spacing;
    }

    Scalar support_radius() const { return Kernel::support_radius(h_); }

    /// \throws invalid_particles when M_i is singular to the pivot tolerance
    template <class Neighbours, class Out>
    void row_weights(std::size_t i, const Neighbours& nb, Out& c) const
    {
        Scalar m[5][5] = {};
        auto basis = [&](std::size_t k, Scalar p[5]) {
            const Scalar xi = -nb[k].dx / h_, eta = -nb[k].dy / h_; // x_j − x_i, scaled
            p[0] = xi;
            p[1] = eta;
            p[2] = xi * xi / Scalar(2);
            p[3] = xi * eta;
            p[4] = eta * eta / Scalar(2);
        };
        for (std::size_t k = 0; k < nb.size(); ++k) {
            Scalar p[5];
            basis(k, p);
            const Scalar w = Kernel::w(nb[k].r / h_, h_);
            for (int r = 0; r < 5; ++r)
                for (int s = 0; s <= r; ++s) m[r][s] += w * p[r] * p[s];
        }
        // Cholesky M = L Lᵀ (lower triangle in place).
        Scalar largest = Scalar(0);
        for (int r = 0; r < 5; ++r) largest = std::max(largest, m[r][r]);
        for (int r = 0; r < 5; ++r) {
            for (int s = 0; s < r; ++s) {
                Scalar v = m[r][s];
                for (int t = 0; t < s; ++t) v -= m[r][t] * m[s][t];
                m[r][s] = v / m[s][s];
            }
            Scalar d = m[r][r];
            for (int t = 0; t < r; ++t) d -= m[r][t] * m[r][t];
            if (!(d > static_cast<Scalar>(prm_.pivot_tolerance) * largest))
                throw invalid_particles("least_squares_laplacian: moment matrix of particle " + std::to_string(i) +
                                        " is singular (pivot " + std::to_string(r) + " = " + to_text(d) + " with " +
                                        std::to_string(nb.size()) +
                                        " neighbours): too few or collinear neighbours for a second-order fit");
            m[r][r] = math::sqrt(d);
        }
        // Solve L y = e, Lᵀ c = y with e = (0, 0, 1, 0, 1).
        Scalar y[5] = {0, 0, 1, 0, 1}, coef[5];
        for (int r = 0; r < 5; ++r) {
            for (int t = 0; t < r; ++t) y[r] -= m[r][t] * y[t];
            y[r] /= m[r][r];
        }
        for (int r = 4; r >= 0; --r) {
            Scalar v = y[r];
            for (int t = r + 1; t < 5; ++t) v -= m[t][r] * coef[t];
            coef[r] = v / m[r][r];
        }
        const Scalar inv_h2 = Scalar(1) / (h_ * h_);
        for (std::size_t k = 0; k < nb.size(); ++k) {
            Scalar p[5];
            basis(k, p);
            Scalar cp = Scalar(0);
            for (int r = 0; r < 5; ++r) cp += coef[r] * p[r];
            c[k] = Kernel::w(nb[k].r / h_, h_) * cp * inv_h2;
        }
    }

private:
    params prm_{};
    Scalar h_ = Scalar(0);
};

} // namespace sphaml::sph
