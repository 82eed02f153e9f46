#pragma once
/// \file
/// Classical (Ruge–Stüben) strength of connection, Eq. (24).

#include <omp.h>

#include <algorithm>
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
    /// Parameters of the classical strength.
    struct params {
        /// θ, the paper's "level reduction factor" (Table 4).
        double theta = 0.25;

        /// \throws invalid_parameter unless 0 < θ < 1
        void validate() const
        {
            if (!(theta > 0.0 && theta < 1.0))
                throw invalid_parameter("classical_strength: theta = " + to_text(theta) + ", expected 0 < theta < 1");
        }
    };

    /// S and Sᵀ of A; rows are judged independently, so S is the same at any thread count.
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
        // One pass over A: each of nt parts of the rows is judged into a buffer of its own, row
        // by row while the row is in L1 (no branch per entry: every column is written, the count
        // moves on when it is strong); the buffers are then copied into place. Rows are
        // independent, so S is the same at any thread count.
        const std::int64_t nt = std::max(1, omp_get_max_threads());
        std::vector<std::vector<Index>> part(static_cast<std::size_t>(nt));
        auto first_row = [&](std::int64_t t) { return n * t / nt; };
#pragma omp parallel for schedule(static, 1)
        for (std::int64_t t = 0; t < nt; ++t) {
            const std::int64_t i0 = first_row(t), i1 = first_row(t + 1);
            auto& mine = part[static_cast<std::size_t>(t)];
            mine.reserve(static_cast<std::size_t>(rp[i1] - rp[i0])); // never reallocates; untouched pages cost nothing
            for (std::int64_t i = i0; i < i1; ++i) {
                Scalar most_negative = Scalar(0);
                for (auto k = rp[i]; k < rp[i + 1]; ++k)
                    most_negative = std::min(most_negative, ci[k] != i ? v[k] : Scalar(0));
                std::size_t count = 0;
                if (most_negative < Scalar(0)) {
                    const Scalar threshold = theta * most_negative; // < 0
                    const std::size_t at = mine.size();
                    mine.resize(at + static_cast<std::size_t>(rp[i + 1] - rp[i]));
                    Index* out = mine.data() + at;
                    for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                        out[count] = ci[k];
                        // Branch-free: both tests are evaluated, as integers (clang warns on bools).
                        count += static_cast<std::size_t>(ci[k] != i) & static_cast<std::size_t>(v[k] <= threshold);
                    }
                    mine.resize(at + count);
                }
                g.s_ptr[i + 1] = static_cast<std::int64_t>(count);
            }
        }
        for (std::int64_t i = 0; i < n; ++i) g.s_ptr[i + 1] += g.s_ptr[i];
        sphaml::detail::resize_prefaulted(g.s, static_cast<std::size_t>(g.s_ptr[n]));
#pragma omp parallel for schedule(static, 1)
        for (std::int64_t t = 0; t < nt; ++t) {
            auto& mine = part[static_cast<std::size_t>(t)];
            std::copy(mine.begin(), mine.end(), g.s.begin() + g.s_ptr[first_row(t)]);
            std::vector<Index>().swap(mine);
        }
        g.build_transpose();
        return g;
    }
};

} // namespace sphaml::aml
