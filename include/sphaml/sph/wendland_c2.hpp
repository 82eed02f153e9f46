#pragma once
/// \file
/// The Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012 normalisation), support 2h.

#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Wendland C2 kernel, support radius 2h.
///
/// 1D: W = σ (1 − q/2)³ (1.5 q + 1), σ = 5/(8h);
/// 2D, 3D: W = σ (1 − q/2)⁴ (2q + 1), σ_2 = 7/(4π h²), σ_3 = 21/(16π h³).
template <class Scalar = double, int Dim = 2>
struct wendland_c2 {
    static_assert(Dim >= 1 && Dim <= 3, "wendland_c2: dimension must be 1, 2 or 3");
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
        if constexpr (Dim == 1) return Scalar(5) / (Scalar(8) * h);
        else if constexpr (Dim == 2) return Scalar(7) / (Scalar(4) * pi * h * h);
        else return Scalar(21) / (Scalar(16) * pi * h * h * h);
    }

    /// W(q, h) with q = r/h.
    static Scalar w(Scalar q, Scalar h)
    {
        if (!(q < Scalar(2))) return Scalar(0);
        const Scalar t = Scalar(1) - q / Scalar(2);
        if constexpr (Dim == 1) return normalisation(h) * t * t * t * (Scalar(1.5) * q + Scalar(1));
        else return normalisation(h) * t * t * t * t * (Scalar(2) * q + Scalar(1));
    }

    /// dW/dq (so dW/dr = dW/dq / h).
    static Scalar dw_dq(Scalar q, Scalar h) { return normalisation(h) * dshape_dq(q); }

    /// dW/dq / σ_d(h), the same at every h.
    static Scalar dshape_dq(Scalar q)
    {
        if (!(q < Scalar(2))) return Scalar(0);
        const Scalar t = Scalar(1) - q / Scalar(2);
        if constexpr (Dim == 1) return Scalar(-3) * q * t * t;
        else return Scalar(-5) * q * t * t * t;
    }
};

} // namespace sphaml::sph
