#pragma once
/// \file
/// HMIS: Ruge–Stüben first pass inside blocks of rows, PMIS across them (De Sterck, Yang and
/// Heys, SIMAX 2006).

#include <cstdint>
#include <string>
#include <vector>

#include "../../core/error.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "../strength/strength_graph.hpp"
#include "cf_splitting.hpp"
#include "pmis_split.hpp"
#include "ruge_stueben_split.hpp"

namespace sphaml::aml {

/// The rows are cut into blocks of `block_rows` (fixed, not one per thread, so the splitting
/// does not depend on the thread count); the Ruge–Stüben first pass splits each block on its
/// own strong couplings, in parallel over blocks; its C points seed PMIS, which decides the
/// points the blocks left without a C point to depend on. On one block it is the Ruge–Stüben
/// first pass.
struct hmis_split {
    /// Parameters of the HMIS splitting.
    struct params {
        /// Rows per block of the Ruge–Stüben first pass.
        std::int64_t block_rows = 16384;
        /// \throws invalid_parameter when block_rows < 1
        void validate() const
        {
            if (block_rows < 1)
                throw invalid_parameter("hmis: block_rows = " + std::to_string(block_rows) + ", expected >= 1");
        }
    };

    /// The HMIS splitting from the strength graph (A itself is not read).
    template <class Scalar, class Index>
    static cf_splitting split(const sparse::csr_matrix<Scalar, Index>& /*a*/, const strength_graph<Index>& g,
                              const params& prm)
    {
        prm.validate();
        const std::int64_t n = g.size();
        cf_splitting cf(static_cast<std::size_t>(n), undecided_point);
        const std::int64_t blocks = (n + prm.block_rows - 1) / prm.block_rows;
#pragma omp parallel for schedule(dynamic, 1)
        for (std::int64_t b = 0; b < blocks; ++b) {
            const std::int64_t lo = b * prm.block_rows, hi = lo + prm.block_rows < n ? lo + prm.block_rows : n;
            strength_graph<Index> local;
            local.s_ptr.assign(static_cast<std::size_t>(hi - lo) + 1, 0);
            for (std::int64_t i = lo; i < hi; ++i) {
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                    if (g.s[k] >= lo && g.s[k] < hi) local.s.push_back(static_cast<Index>(g.s[k] - lo));
                local.s_ptr[static_cast<std::size_t>(i - lo) + 1] = static_cast<std::int64_t>(local.s.size());
            }
            local.build_transpose();
            // Last-changed ties: on the fast AML-CG configuration (HMIS, extended+i) the lowest-index
            // ones coarsen a lattice regularly but cost more than they save (Np = 1024: operator
            // complexity 1.46 -> 1.59 for 10 -> 9 iterations, split time doubled).
            const cf_splitting part =
                ruge_stueben_split::first_pass(local, ruge_stueben_split::tie_break::last_changed);
            // Only the C points are kept: F points are decided again across blocks.
            for (std::int64_t i = lo; i < hi; ++i)
                if (part[static_cast<std::size_t>(i - lo)] == coarse_point) cf[i] = coarse_point;
        }
        detail::pmis_complete(g, cf);
        return cf;
    }
};

} // namespace sphaml::aml
