#pragma once
/// \file
/// Cycle shapes of the solution phase (Algorithm 3 applied recursively, Fig. 2).

#include <string>

#include "../core/error.hpp"

namespace sphaml::aml {

/// V, W and F: Algorithm 3 applied recursively (Fig. 2). K: the Krylov cycle of Notay &
/// Vassilevski (2008) — on every coarse level the correction is two steps of flexible CG
/// preconditioned by the next level's K-cycle (the second skipped when the first already
/// reduced the residual by k_cycle_threshold), which keeps the factor flat as levels are
/// added. K depends on its input non-linearly, so it serves the stand-alone AML iteration,
/// not a fixed preconditioner for CG or GMRES.
enum class cycle_type { V, W, F, K };

/// The cycle's letter: "V", "W", "F" or "K".
inline const char* to_string(cycle_type c)
{
    switch (c) {
    case cycle_type::V: return "V";
    case cycle_type::W: return "W";
    case cycle_type::F: return "F";
    case cycle_type::K: return "K";
    }
    return "?";
}

/// A cycle chosen at solve time: one setup serves V(ν1,ν2), W(ν1,ν2) and F(ν1,ν2).
struct cycle_params {
    /// The cycle shape.
    cycle_type type = cycle_type::V;
    int nu1 = 2; ///< pre-smoothing sweeps (Table 4 "internal iterations")
    int nu2 = 2; ///< post-smoothing sweeps
    /// Post-smoothing runs the smoother's backward sweep (rows in reverse order). With forward
    /// Gauss–Seidel before and backward after, V(ν,ν) is a symmetric preconditioner for CG at
    /// half the cost of symmetric Gauss–Seidel on both legs (hypre's relax types 13/14 do the
    /// same). Only for smoothers that have sweep_backward (Gauss–Seidel, multicolour, hybrid).
    bool backward_post = false;
    /// K-cycle: skip the second Krylov step when ‖r₁‖ ≤ threshold · ‖r₀‖ (Notay's t = 0.25).
    double k_cycle_threshold = 0.25;

    /// \throws invalid_parameter when ν1 or ν2 is negative, both are zero, or k_cycle_threshold
    ///         is outside [0, 1)
    void validate() const
    {
        if (nu1 < 0 || nu2 < 0 || nu1 + nu2 == 0)
            throw invalid_parameter("cycle: nu1 = " + std::to_string(nu1) + ", nu2 = " + std::to_string(nu2) +
                                    ", expected nu1, nu2 >= 0 and nu1 + nu2 >= 1");
        if (!(k_cycle_threshold >= 0.0 && k_cycle_threshold < 1.0))
            throw invalid_parameter("cycle: k_cycle_threshold = " + std::to_string(k_cycle_threshold) +
                                    ", expected 0 <= k_cycle_threshold < 1");
    }
};

} // namespace sphaml::aml
