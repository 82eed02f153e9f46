#pragma once
/// \file
/// The cubic B-spline kernel of Monaghan & Lattanzio (1985), support 2h.

#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Cubic spline kernel, support radius 2h.
///
/// W = σ (1 − 1.5 q² + 0.75 q³) for q < 1, σ 0.25 (2 − q)³ for 1 ≤ q < 2,
/// σ_1 = 2/(3h), σ_2 = 10/(7π h²), σ_3 = 1/(π h³).
template <class Scalar = double, int Dim = 2>
struct cubic_spline {
    static_assert(Dim >= 1 && Dim <= 3, "cubic_spline: dimension must be 1, 2 or 3");
    /// Spatial dimension of the normalisation: 1, 2 or 3.
    static constexpr int dimension = Dim;
    /// Floating-point type.
    using scalar_type = Scalar;

    /// Support in units of h: W = 0 for q = r/h ≥ 2.
    static constexpr Scalar support_factor() { return Scalar(2); }
    /// Support radius, support_factor() · h.
    static Scalar support_radius(Scalar h) { return support_factor() * h; }

    /// The normalisation σ_d(h).
    static Scalar normalisation(Scalar h)
    {
        const Scalar pi = math::pi<Scalar>();
        if constexpr (Dim == 1) return Scalar(2) / (Scalar(3) * h);
        else if constexpr (Dim == 2) return Scalar(10) / (Scalar(7) * pi * h * h);
        else return Scalar(1) / (pi * h * h * h);
    }

    /// W(q, h) with q = r/h.
    static Scalar w(Scalar q, Scalar h)
    {
        if (!(q < Scalar(2))) return Scalar(0);
        if (q < Scalar(1)) return normalisation(h) * (Scalar(1) - Scalar(1.5) * q * q + Scalar(0.75) * q * q * q);
        const Scalar t = Scalar(2) - q;
        return normalisation(h) * Scalar(0.25) * t * t * t;
    }

    /// dW/dq (so dW/dr = dW/dq / h).
    static Scalar dw_dq(Scalar q, Scalar h) { return normalisation(h) * dshape_dq(q); }

    /// dW/dq / σ_d(h), the same at every h.
    static Scalar dshape_dq(Scalar q)
    {
        if (!(q < Scalar(2))) return Scalar(0);
        if (q < Scalar(1)) return Scalar(-3) * q + Scalar(2.25) * q * q;
        const Scalar t = Scalar(2) - q;
        return Scalar(-0.75) * t * t;
    }
};

} // namespace sphaml::sph
