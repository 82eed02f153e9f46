#pragma once
/// \file
/// Cycle shapes of the solution phase (Algorithm 3 applied recursively, Fig. 2).

#include <string>

#include "../core/error.hpp"

namespace sphaml::aml {

enum class cycle_type { V, W, F };

inline const char* to_string(cycle_type c)
{
    switch (c) {
    case cycle_type::V: return "V";
    case cycle_type::W: return "W";
    case cycle_type::F: return "F";
    }
    return "?";
}

/// A cycle chosen at solve time: one setup serves V(ν1,ν2), W(ν1,ν2) and F(ν1,ν2).
struct cycle_params {
    cycle_type type = cycle_type::V;
    int nu1 = 2; ///< pre-smoothing sweeps (Table 4 "internal iterations")
    int nu2 = 2; ///< post-smoothing sweeps
    /// Post-smoothing runs the smoother's backward sweep (rows in reverse order). With forward
    /// Gauss–Seidel before and backward after, V(ν,ν) is a symmetric preconditioner for CG at
    /// half the cost of symmetric Gauss–Seidel on both legs (hypre's relax types 13/14 do the
    /// same). Only for smoothers that have sweep_backward (Gauss–Seidel, multicolour, hybrid).
    bool backward_post = false;

    void validate() const
    {
        if (nu1 < 0 || nu2 < 0 || nu1 + nu2 == 0)
            throw invalid_parameter("cycle: nu1 = " + std::to_string(nu1) + ", nu2 = " + std::to_string(nu2) +
                                    ", expected nu1, nu2 >= 0 and nu1 + nu2 >= 1");
    }
};

} // namespace sphaml::aml
