#pragma once
/// \file
/// Direct interpolation (Stüben 2001, Sec. 7.2.1): only the direct C couplings of a row.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "../../core/error.hpp"
#include "../../core/scalar.hpp"
#include "../../sparse/csr_matrix.hpp"
#include "../split/cf_splitting.hpp"
#include "../strength/strength_graph.hpp"
#include "interpolation_rows.hpp"

namespace sphaml::aml {

/// w_ij = −α_i a_ij / a_ii for negative a_ij and −β_i a_ij / a_ii for positive a_ij, j ∈ C_i,
/// with α_i = Σ_{k≠i} a_ik⁻ / Σ_{k∈C_i} a_ik⁻ and β_i = Σ_{k≠i} a_ik⁺ / Σ_{k∈C_i} a_ik⁺
/// (positive couplings are lumped into the diagonal when C_i has none). Cheaper and sparser
/// than standard interpolation, weaker on strong F–F couplings.
struct direct_interpolation {
    /// Parameters of direct interpolation.
    struct params {
        /// Optional truncation of weights below this fraction of the row's largest (0: off).
        double truncation = 0.0;
        /// At most this many weights per row, the largest kept (hypre's PMaxElmts; 0: no limit).
        int max_elements = 0;

        /// \throws invalid_parameter when truncation is outside [0, 1) or max_elements < 0
        void validate() const
        {
            detail::validate_truncation("direct_interpolation", truncation);
            detail::validate_max_elements("direct_interpolation", max_elements);
        }
    };

    /// P (n × number of C points) from A, its strength graph and the splitting; C points get
    /// identity rows.
    template <class Scalar, class Index>
    static sparse::csr_matrix<Scalar, Index> build(const sparse::csr_matrix<Scalar, Index>& a,
                                                   const strength_graph<Index>& g, const cf_splitting& cf,
                                                   const params& prm)
    {
        prm.validate();
        const auto& rp = a.row_ptr();
        const auto& ci = a.col_idx();
        const auto& v = a.values();
        const std::size_t n = cf.size();
        auto make_marks = [n] { return std::vector<Index>(n, Index(-1)); }; // the row that marked a point strong
        return detail::assemble_prolongation<Scalar, Index>(
            cf, prm.truncation, prm.max_elements, make_marks,
            [&](std::vector<Index>& strong_of, std::int64_t i, std::vector<std::pair<Index, Scalar>>& out) {
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) strong_of[g.s[k]] = static_cast<Index>(i);
                Scalar diag = Scalar(0), all_neg = Scalar(0), all_pos = Scalar(0), c_neg = Scalar(0), c_pos = Scalar(0);
                for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                    const auto j = ci[k];
                    if (j == i) { diag = v[k]; continue; }
                    const bool interp = strong_of[j] == i && cf[j] == coarse_point;
                    if (v[k] < Scalar(0)) { all_neg += v[k]; if (interp) c_neg += v[k]; }
                    else { all_pos += v[k]; if (interp) c_pos += v[k]; }
                }
                if (c_pos == Scalar(0)) diag += all_pos; // no positive C coupling to carry them
                if (diag == Scalar(0) || c_neg == Scalar(0)) return;
                const Scalar alpha = all_neg / c_neg, beta = c_pos != Scalar(0) ? all_pos / c_pos : Scalar(0);
                for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                    const auto j = ci[k];
                    if (j == i || strong_of[j] != i || cf[j] != coarse_point) continue;
                    out.emplace_back(j, -(v[k] < Scalar(0) ? alpha : beta) * v[k] / diag);
                }
            });
    }
};

} // namespace sphaml::aml
