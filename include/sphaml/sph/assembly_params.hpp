#pragma once
/// \file
/// The assembly's own parameters (the Laplacian has its own), and how its parallel steps
/// report the first bad particle.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"

namespace sphaml::sph {

/// Parameters of the assembly itself (the Laplacian has its own).
struct assembly_params {
    /// Two particles closer than this times Δx are coincident: an error, not a huge weight.
    double coincidence_factor = 1e-8;
    /// Only unknowns row_begin … row_end − 1 have their rows assembled; every other unknown
    /// gets the identity row (1 on the diagonal, 0 in b). A rank of a decomposed layout
    /// assembles so the rows it owns, with its halo particles as columns only. The defaults
    /// assemble every row.
    ///@{
    std::size_t row_begin = 0, row_end = std::numeric_limits<std::size_t>::max();
    ///@}
    /// When not empty, one flag per unknown: only the flagged unknowns inside the range above
    /// have their rows assembled. A rank whose owned and halo particles are interleaved (a
    /// partition of a user layout, kept in the serial order so that each row sums its
    /// neighbours as the serial assembly does) marks its owned rows so.
    std::vector<std::uint8_t> row_mask{};
    /// When positive, the neighbour search's cell side (cell_list's cell_side): a rank of a
    /// partitioned layout passes the whole layout's automatic side, so that its particles are
    /// binned, and their neighbours visited, as in the serial assembly. 0: automatic.
    double cell_side = 0.0;
    /// A mean-zero Neumann problem is refused when |∫ f dV − ∮ g_N dS| exceeds this fraction
    /// of ∫ |f| dV + ∮ |g_N| dS (the quadrature over the particles is second order on the unit
    /// box's lattice).
    double balance_tolerance = 1e-2;
    /// With the user's neighbour lists: search once more and refuse lists that miss a pair
    /// inside the support (the check costs one neighbour search; false trusts the lists).
    bool check_neighbour_lists = true;
    /// The rows will carry a time term σ w_k ψ_k with σ > 0 (an implicit time step adds it,
    /// with w = linear_system::time_weight): every equation row then holds ψ_k to a value, so
    /// a scene with Neumann data on every wall is regular as it stands. Its first row is not
    /// pinned, its data need not balance, and no component needs a Dirichlet particle.
    bool time_dependent = false;
};

/// What a Laplacian's neumann_row_weights returns (void for one without wall rows).
template <class Laplacian>
using neumann_row_of = typename Laplacian::neumann_row;

namespace detail {
/// First failure found by any thread; the one of the lowest row wins, so the message does
/// not depend on timing.
struct first_failure {
    std::int64_t row = std::numeric_limits<std::int64_t>::max();
    std::string message;
    int kind = 0; // 1 invalid_particles, 2 invalid_parameter

    void record(std::int64_t r, int k, std::string msg)
    {
#pragma omp critical(sphaml_first_failure)
        if (r < row) {
            row = r;
            kind = k;
            message = std::move(msg);
        }
    }
    void rethrow() const
    {
        if (kind == 1) throw invalid_particles(message);
        if (kind == 2) throw invalid_parameter(message);
    }
};
} // namespace detail

} // namespace sphaml::sph
