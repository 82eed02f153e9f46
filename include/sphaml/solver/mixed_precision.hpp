#pragma once
/// \file
/// A hierarchy in a narrower scalar (float) as the preconditioner of a Krylov method in the
/// system's scalar (double): the cycle moves 8 bytes per stored entry instead of 12, and the
/// outer method still reaches double accuracy because it forms its residual in double; the
/// preconditioner only has to be a good approximation of A⁻¹ (AMGCL's mixed-precision backends,
/// deal.II's float multigrid inside double CG).

#include <vector>

#include "../aml/cycle.hpp"
#include "../sparse/precision_cast.hpp"

namespace sphaml::solver {

/// z = one cycle of a hierarchy in Hierarchy's scalar on A z = r, with r and z in the outer
/// method's scalar: r is rounded in, z widened out.
template <class Hierarchy>
struct mixed_precision_preconditioner {
    /// The hierarchy's (narrower) scalar.
    using inner_scalar = typename Hierarchy::matrix::scalar_type;
    const Hierarchy& h;        ///< built from a precision_cast of the outer matrix (referenced)
    aml::cycle_params cycle{}; ///< the cycle applied once per preconditioning

    /// Preconditions with one `c` cycle of `hierarchy`.
    mixed_precision_preconditioner(const Hierarchy& hierarchy, aml::cycle_params c) : h(hierarchy), cycle(c) {}

    /// z = one cycle from z = 0 on r, in the hierarchy's scalar.
    template <class Scalar>
    void apply(const std::vector<Scalar>& r, std::vector<Scalar>& z) const
    {
        sparse::precision_cast(r, r_);
        h.precondition(cycle, r_, z_);
        sparse::precision_cast(z_, z);
    }

private:
    mutable std::vector<inner_scalar> r_, z_; // the cycle's right-hand side and result
};

} // namespace sphaml::solver
