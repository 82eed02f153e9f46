#pragma once
/// \file
/// The implicit schemes of a heat step along the particles' paths, dψ/dt = L ψ + q with L the
/// assembled ∇·(k ∇·): implicit Euler (first order) and BDF2 (second order).
///
/// BDF2 rather than Crank–Nicolson: it is L-stable, so the stiff modes of a diffusion step
/// (|λ| Δt ∝ Δt/Δx² ≫ 1) are damped instead of flipped from step to step, and it needs the
/// values only at the particles — ψⁿ and ψⁿ⁻¹ travel with them — where Crank–Nicolson needs
/// L ψⁿ on the previous layout, a second operator a moving step would keep or rebuild.

#include <cmath>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::transient {

/// The time discretisation of a step.
enum class time_scheme {
    implicit_euler, ///< (ψⁿ⁺¹ − ψⁿ)/Δt = L ψⁿ⁺¹ + qⁿ⁺¹: first order
    bdf2,           ///< (3ψⁿ⁺¹ − 4ψⁿ + ψⁿ⁻¹)/(2Δt) = L ψⁿ⁺¹ + qⁿ⁺¹: second order; its first step is Euler's
};

/// "euler" or "bdf2", as sphaml-timestep --scheme takes them.
inline const char* to_string(time_scheme s)
{
    switch (s) {
    case time_scheme::implicit_euler: return "euler";
    case time_scheme::bdf2: return "bdf2";
    }
    return "unknown";
}

/// A step's scheme as the linear system it solves, (A + σ W) ψⁿ⁺¹ = b + W (a₀ ψⁿ + a₁ ψⁿ⁻¹)/Δt,
/// with A = −L and W the rows' time weights.
struct step_coefficients {
    double sigma = 0.0;   ///< σ = c₀/Δt: c₀ = 1 (Euler), 3/2 (BDF2)
    double current = 0.0; ///< a₀: 1 (Euler), 2 (BDF2)
    double previous = 0.0; ///< a₁: 0 (Euler), −1/2 (BDF2)

    /// The coefficients of `s` at step size dt; BDF2 without a previous value is Euler.
    /// \throws invalid_parameter for a step size that is not positive and finite
    static step_coefficients of(time_scheme s, double dt, bool has_previous)
    {
        if (!(dt > 0.0) || !std::isfinite(dt))
            throw invalid_parameter("time step: dt = " + to_text(dt) + ", expected a positive finite step");
        if (s == time_scheme::bdf2 && has_previous) return {1.5 / dt, 2.0, -0.5};
        return {1.0 / dt, 1.0, 0.0};
    }
};

} // namespace sphaml::transient
