#pragma once
/// \file
/// What a time stepper keeps of its multigrid hierarchy from one step to the next. Rows are
/// particles, whose identity and count do not change while they move, so a hierarchy built on
/// one step's matrix still maps the next step's unknowns — the reuse a particle library can
/// make and a matrix library cannot.

#include <cmath>
#include <string>

#include "../core/error.hpp"
#include "../core/scalar.hpp"

namespace sphaml::transient {

/// A step's hierarchy: built afresh, partly kept, or chosen by the measured cost.
enum class reuse_policy {
    fresh,         ///< a fresh setup every step (the baseline)
    interpolation, ///< keep P and R; Galerkin products and smoothers anew (AMGCL's rebuild)
    splitting,     ///< keep the C/F splitting by particle; strength, P, Galerkin products anew
    hierarchy,     ///< keep the whole hierarchy; only the finest smoother anew on the new matrix
    automatic,     ///< keep the hierarchy while it pays, set up afresh when the measured cost says so
};

/// "fresh", "interpolation", "splitting", "hierarchy" or "auto", as sphaml-timestep --reuse takes them.
inline const char* to_string(reuse_policy r)
{
    switch (r) {
    case reuse_policy::fresh: return "fresh";
    case reuse_policy::interpolation: return "interpolation";
    case reuse_policy::splitting: return "splitting";
    case reuse_policy::hierarchy: return "hierarchy";
    case reuse_policy::automatic: return "auto";
    }
    return "unknown";
}

/// The rule of reuse_policy::automatic. It keeps the whole hierarchy (only the finest smoother
/// renewed) and sets up afresh on the next step when either
/// - a step took more than `extra_iterations` iterations above the last fresh setup's, or
/// - the iterations above it, summed since that setup and priced at its seconds per
///   iteration, cost more than `cost_fraction` of its setup seconds (the setup then pays for
///   itself), or
/// - `max_age` steps have passed since it (0: no limit).
/// A solve that does not converge on a kept hierarchy is repeated once on a fresh one.
struct automatic_reuse_params {
    int extra_iterations = 2; ///< iterations above the last fresh setup's a step may take
    double cost_fraction = 1.0; ///< of a setup's seconds the extra iterations may cost
    int max_age = 0;            ///< steps between fresh setups at most; 0: no limit

    /// \throws invalid_parameter naming the bad value
    void validate() const
    {
        if (extra_iterations < 0)
            throw invalid_parameter("automatic reuse: extra_iterations = " + std::to_string(extra_iterations) +
                                    ", expected >= 0");
        if (!(cost_fraction > 0.0) || !std::isfinite(cost_fraction))
            throw invalid_parameter("automatic reuse: cost_fraction = " + to_text(cost_fraction) +
                                    ", expected a positive finite value");
        if (max_age < 0)
            throw invalid_parameter("automatic reuse: max_age = " + std::to_string(max_age) + ", expected >= 0");
    }
};

} // namespace sphaml::transient
