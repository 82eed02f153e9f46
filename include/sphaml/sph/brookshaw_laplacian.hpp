#pragma once
/// \file
/// The Brookshaw SPH Laplacian (Eqs. 5, 6, 11) in difference form.

#include <algorithm>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "conductivity.hpp"
#include "particle_fields.hpp"
#include "quintic_spline.hpp"

namespace sphaml::sph {

/// ∇²ψ_i ≈ Σ_j c_ij (ψ_j − ψ_i),  c_ij = −2 V_j (x_ij·∇_i W_ij) / r_ij²  (Eq. 11),
/// with x_ij·∇_i W_ij = r_ij dW/dr, so c_ij = −2 V_j (dW/dq) / (h r_ij) > 0.
///
/// Symmetric whenever the volumes V_j are equal (the paper's V_j = m_j/ρ_j = Δx², Δx³ in 3D),
/// and the resulting −L is an M-matrix. With per-particle volumes and smoothing lengths
/// (particle_set::set_volumes, set_smoothing_lengths) the pair uses V_j and the mean length
/// h_ij = (h_i + h_j) / 2, which is symmetric in i and j (so is the support R h_ij: j is i's
/// neighbour exactly when i is j's), and row i is scaled by V_i / V̄ (row_scale), which keeps
/// −L symmetric: V_i c_ij = −2 V_i V_j (dW/dq)(r_ij/h_ij) / (h_ij r_ij) is. The paper uses no ghost particles: near the boundary
/// the kernel support is truncated. The factor 2 of Eq. (11) holds in any dimension:
/// ∫ (x⊗x)(x·∇W)/r² dV = −I, since the isotropic average's 1/d cancels the d of
/// ∫ x·∇W dV = −d ∫ W dV. The dimension enters only through the kernel's normalisation and
/// the volume.
/// \tparam Kernel  a kernel type (quintic_spline<double, 2> in the paper, quintic_spline<double, 3> in 3D) with
///                 dimension, support_radius(h), normalisation(h) = σ_d(h) and
///                 dshape_dq(q) = (dW/dq)(q, h) / σ_d(h)
template <class Kernel = quintic_spline<double, 2>>
struct brookshaw_laplacian {
    /// The kernel.
    using kernel_type = Kernel;
    /// The kernel's floating-point type.
    using scalar_type = typename Kernel::scalar_type;
    /// Shorthand for scalar_type.
    using Scalar = scalar_type;

    /// Parameters of the Brookshaw Laplacian.
    struct params {
        /// h = κ Δx; the paper's κ = 1 gives the 25-point stencil of the uniform lattice.
        double kappa = 1.0;
        /// Particle volume V_j = m_j/ρ_j; 0 means Δx^d (Δx², the paper's choice, in 2D).
        double volume = 0.0;
        /// How a scene's conductivity enters c_ij (scenes without one never use it): the
        /// harmonic mean (the Cleary–Monaghan form, the default), the arithmetic mean, or
        /// interface_series for materials (piecewise-constant k).
        conductivity_treatment conductivity = conductivity_treatment::harmonic_mean;

        /// \throws invalid_parameter when κ is not positive and finite, the volume is negative or
        ///         not finite, or the conductivity treatment is one of the least-squares fits
        void validate() const
        {
            if (conductivity == conductivity_treatment::gradient_fit ||
                conductivity == conductivity_treatment::interface_fit)
                throw invalid_parameter(std::string("brookshaw_laplacian: conductivity = ") + to_string(conductivity) +
                                        ", expected harmonic, arithmetic or interface (the fits belong to the "
                                        "least-squares operator)");
            if (!(kappa > 0.0) || !math::isfinite(kappa))
                throw invalid_parameter("brookshaw_laplacian: kappa = " + to_text(kappa) +
                                        ", expected a positive finite smoothing-length factor");
            if (!(volume >= 0.0) || !math::isfinite(volume))
                throw invalid_parameter("brookshaw_laplacian: volume = " + to_text(volume) +
                                        ", expected a finite value >= 0 (0 = dx^d)");
        }
    };

    brookshaw_laplacian() = default;
    /// With parameters prm.
    /// \throws invalid_parameter when prm is out of range
    explicit brookshaw_laplacian(params prm) : prm_(prm) { prm_.validate(); }

    /// The parameters.
    const params& parameters() const { return prm_; }
    /// Its short name: "brookshaw".
    std::string name() const { return "brookshaw"; }

    /// Called once per particle set: fixes h and V from the mean spacing Δx, or takes the
    /// particles' own volumes and smoothing lengths (which replace params::volume and κ Δx).
    void prepare(Scalar spacing, particle_fields<Scalar> fields = {})
    {
        prm_.validate();
        fields_ = fields;
        h_ = static_cast<Scalar>(prm_.kappa) * spacing;
        Scalar cell = spacing * spacing;
        if constexpr (Kernel::dimension == 3) cell *= spacing;
        volume_ = prm_.volume > 0.0 ? static_cast<Scalar>(prm_.volume) : cell;
        if (fields_.smoothing_length) h_ = fields_.largest_smoothing_length();
        mean_volume_ = fields_.mean_volume(volume_); // equal volumes: row_scale 1, the uniform matrix
    }

    /// Neighbour search radius (the largest pair's, with per-particle smoothing lengths).
    Scalar support_radius() const { return Kernel::support_radius(h_); }
    /// The support of the pair i, j: R h_ij, h_ij = (h_i + h_j) / 2 (support_radius() without
    /// per-particle smoothing lengths).
    Scalar pair_support(std::size_t i, std::size_t j) const
    {
        if (!fields_.smoothing_length) return support_radius();
        return Kernel::support_radius(fields_.pair_smoothing_length(i, j));
    }
    /// Whether the supports differ from pair to pair (per-particle smoothing lengths).
    bool variable_support() const { return fields_.smoothing_length != nullptr; }
    /// The factor row i is scaled by, V_i / V̄ with V̄ the mean volume (1 without per-particle
    /// volumes): it keeps −L symmetric where the volumes differ.
    Scalar row_scale(std::size_t i) const { return fields_.volume ? (*fields_.volume)[i] / mean_volume_ : Scalar(1); }

    /// Weights c_ij of particle i's neighbours: `nb` holds (dx, dy[, dz], r) per neighbour,
    /// the result goes to `c` (same order).
    template <class Neighbours, class Out>
    void row_weights(std::size_t i, const Neighbours& nb, Out& c) const
    {
        if (fields_.any()) {
            for (std::size_t k = 0; k < nb.size(); ++k) {
                const Scalar h = fields_.smoothing_length ? fields_.pair_smoothing_length(i, nb[k].j) : h_;
                const Scalar v = fields_.volume ? (*fields_.volume)[nb[k].j] : volume_;
                const Scalar inv_h = Scalar(1) / h, r = nb[k].r;
                c[k] = Scalar(-2) * v * Kernel::normalisation(h) * inv_h * Kernel::dshape_dq(r * inv_h) / r;
            }
            return;
        }
        // c = −2 V σ(h) / h · (dW/dq / σ)(r/h) / r with the constant factor taken once: one
        // division per neighbour instead of three (r/h, σ(h), h r).
        const Scalar inv_h = Scalar(1) / h_, scale = Scalar(-2) * volume_ * Kernel::normalisation(h_) * inv_h;
        for (std::size_t k = 0; k < nb.size(); ++k) {
            const Scalar r = nb[k].r;
            c[k] = scale * Kernel::dshape_dq(r * inv_h) / r;
        }
    }

    /// Weights of ∇·(k ∇ψ)_i ≈ Σ_j k_ij c_ij (ψ_j − ψ_i), with k_ij the mean of k_i and k_j that
    /// params::conductivity names; `k` is the assembly's conductivity_field.
    template <class Neighbours, class Conductivity, class Out>
    void conductive_row_weights(std::size_t i, const Neighbours& nb, const Conductivity& k, Out& c) const
    {
        row_weights(i, nb, c);
        for (std::size_t m = 0; m < nb.size(); ++m) c[m] *= k.pair(prm_.conductivity, i, nb[m]);
    }

private:
    params prm_{};
    particle_fields<Scalar> fields_{};
    Scalar h_ = Scalar(0), volume_ = Scalar(0), mean_volume_ = Scalar(0);
};

} // namespace sphaml::sph
