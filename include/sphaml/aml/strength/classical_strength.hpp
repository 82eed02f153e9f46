#pragma once
/// \file
/// Classical (Ruge–Stüben) strength of connection, Eq. (24).

#include <cstdint>
#include <string>
#include <vector>

#include "../../core/error.hpp"
#include "../../core/prefault.hpp"
#include "../../core/scalar.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "strength_graph.hpp"

namespace sphaml::aml {

/// S_i = { j ≠ i : −a_ij ≥ θ max_{k≠i, a_ik<0} |a_ik| }  (Eq. 24).
/// Only negative couplings can be strong; a row with none has S_i = ∅.
/// Makes no symmetry assumption: row i is judged by row i alone.
struct classical_strength {
    struct params {
        /// θ, the paper's "level reduction factor" (Table 4).
        double theta = 0.25;

        void validate() const
        {
            if (!(theta > 0.0 && theta < 1.0))
                throw invalid_parameter("classical_strength: theta = " + to_text(theta) + ", expected 0 < theta < 1");
        }
    };

    template <class Scalar, class Index>
    static strength_graph<Index> build(const sparse::csr_matrix<Scalar, Index>& a, const params& prm)
    {
        prm.validate();
        const std::int64_t n = a.rows();
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const Scalar theta = static_cast<Scalar>(prm.theta);
        strength_graph<Index> g;
        sphaml::detail::resize_prefaulted(g.s_ptr, static_cast<std::size_t>(n) + 1); // g is new: all zeros
        std::vector<Scalar> threshold(static_cast<std::size_t>(n));
        // Rows are independent: count, then fill, both in parallel (the same S at any thread count).
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            Scalar most_negative = Scalar(0);
            for (auto k = rp[i]; k < rp[i + 1]; ++k)
                if (ci[k] != i && v[k] < most_negative) most_negative = v[k];
            threshold[i] = theta * most_negative; // ≤ 0
            std::int64_t count = 0;
            if (most_negative < Scalar(0))
                for (auto k = rp[i]; k < rp[i + 1]; ++k)
                    if (ci[k] != i && v[k] <= threshold[i]) ++count;
            g.s_ptr[i + 1] = count;
        }
        for (std::int64_t i = 0; i < n; ++i) g.s_ptr[i + 1] += g.s_ptr[i];
        sphaml::detail::resize_prefaulted(g.s, static_cast<std::size_t>(g.s_ptr[n]));
#pragma omp parallel for schedule(static)
        for (std::int64_t i = 0; i < n; ++i) {
            if (g.s_ptr[i + 1] == g.s_ptr[i]) continue;
            auto out = g.s_ptr[i];
            for (auto k = rp[i]; k < rp[i + 1]; ++k)
                if (ci[k] != i && v[k] <= threshold[i]) g.s[out++] = ci[k];
        }
        g.build_transpose();
        return g;
    }
};

} // namespace sphaml::aml
