#pragma once
/// \file
/// The quintic spline of Morris (1996), the kernel of the paper (Eq. 7, ref. [38]).

#include "../core/scalar.hpp"

namespace sphaml::sph {

/// Quintic spline kernel, support radius 3h.
///
/// W(q) = σ_d [ (3−q)⁵ − 6(2−q)⁵ + 15(1−q)⁵ ], each bracket only while positive,
/// with σ_1 = 1/(120 h), σ_2 = 7/(478 π h²), σ_3 = 1/(120 π h³) (each checked by quadrature in the tests).
/// \tparam Dim     spatial dimension (1, 2 or 3)
/// \tparam Scalar  floating-point type
template <class Scalar = double, int Dim = 2>
struct quintic_spline {
    static_assert(Dim >= 1 && Dim <= 3, "quintic_spline: dimension must be 1, 2 or 3");
    /// Spatial dimension of the normalisation: 1, 2 or 3.
    static constexpr int dimension = Dim;
    /// Floating-point type.
    using scalar_type = Scalar;

    /// Support in units of h: W = 0 for q = r/h ≥ 3.
    static constexpr Scalar support_factor() { return Scalar(3); }
    /// Support radius, support_factor() · h.
    static Scalar support_radius(Scalar h) { return support_factor() * h; }

    /// The normalisation σ_d(h) = α_{w,d} / h^d.
    static Scalar normalisation(Scalar h)
    {
        const Scalar pi = math::pi<Scalar>();
        if constexpr (Dim == 1) return Scalar(1) / (Scalar(120) * h);
        else if constexpr (Dim == 2) return Scalar(7) / (Scalar(478) * pi * h * h);
        else return Scalar(1) / (Scalar(120) * pi * h * h * h);
    }

    /// W(q, h) with q = r/h.
    static Scalar w(Scalar q, Scalar h)
    {
        if (!(q < Scalar(3))) return Scalar(0);
        const Scalar a = Scalar(3) - q, b = Scalar(2) - q, c = Scalar(1) - q;
        Scalar f = pow5(a);
        if (q < Scalar(2)) f -= Scalar(6) * pow5(b);
        if (q < Scalar(1)) f += Scalar(15) * pow5(c);
        return normalisation(h) * f;
    }

    /// dW/dq (so dW/dr = dW/dq / h).
    static Scalar dw_dq(Scalar q, Scalar h) { return normalisation(h) * dshape_dq(q); }

    /// dW/dq / σ_d(h), the same at every h: a loop over neighbours at one h multiplies by σ
    /// once instead of computing it (a division) per neighbour.
    static Scalar dshape_dq(Scalar q)
    {
        if (!(q < Scalar(3))) return Scalar(0);
        const Scalar a = Scalar(3) - q, b = Scalar(2) - q, c = Scalar(1) - q;
        Scalar f = Scalar(-5) * pow4(a);
        if (q < Scalar(2)) f += Scalar(30) * pow4(b);
        if (q < Scalar(1)) f -= Scalar(75) * pow4(c);
        return f;
    }

private:
    static Scalar pow4(Scalar x) { const Scalar x2 = x * x; return x2 * x2; }
    static Scalar pow5(Scalar x) { return pow4(x) * x; }
};

} // namespace sphaml::sph
