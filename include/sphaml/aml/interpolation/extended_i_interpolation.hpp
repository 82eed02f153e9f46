#pragma once
/// \file
/// Extended+i interpolation (De Sterck, Falgout, Nolting & Yang 2008): interpolates from
/// the C points of the strong F neighbours as well, so F–F couplings without a common C
/// point are still carried, and keeps the V-cycle factor flat under refinement.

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

/// For i ∈ F with strong F neighbours F_i^s, Ĉ_i = C_i ∪ ⋃_{k∈F_i^s} C_k and
///   w_ij = −( a_ij + Σ_{k∈F_i^s} a_ik ā_kj / Σ_{l∈Ĉ_i∪{i}} ā_kl ) / ã_ii,   j ∈ Ĉ_i,
///   ã_ii = a_ii + Σ_{n∈N_i^w∖Ĉ_i} a_in + Σ_{k∈F_i^s} a_ik ā_ki / Σ_{l∈Ĉ_i∪{i}} ā_kl,
/// with ā_kl = a_kl when its sign is opposite to a_kk's, else 0.
/// Denser P than standard interpolation; `truncation` drops the smallest weights
/// (relative to the row's largest) to bound the operator complexity.
struct extended_i_interpolation {
    /// Parameters of extended+i interpolation.
    struct params {
        /// Truncation of weights below this fraction of the row's largest (0: off).
        double truncation = 0.2;
        /// At most this many weights per row, the largest kept (hypre's PMaxElmts; 0: no limit).
        int max_elements = 0;

        /// \throws invalid_parameter when truncation is outside [0, 1) or max_elements < 0
        void validate() const
        {
            detail::validate_truncation("extended_i_interpolation", truncation);
            detail::validate_max_elements("extended_i_interpolation", max_elements);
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
        const auto& d = a.diagonal();
        const std::size_t n = cf.size();

        struct scratch {
            std::vector<Index> strong_of, slot_of, slot_row; // row tags and slots, per fine point
            std::vector<Scalar> weight;
            std::vector<Index> cols;
            std::vector<std::pair<std::int64_t, Scalar>> shares; // one F neighbour's row in Ĉ_i ∪ {i}
        };
        auto make_scratch = [n] {
            return scratch{std::vector<Index>(n, Index(-1)), std::vector<Index>(n, Index(-1)),
                           std::vector<Index>(n, Index(-1)), {}, {}, {}};
        };
        return detail::assemble_prolongation<Scalar, Index>(
            cf, prm.truncation, prm.max_elements, make_scratch,
            [&](scratch& s, std::int64_t i, std::vector<std::pair<Index, Scalar>>& out) {
                s.weight.clear();
                s.cols.clear();
                auto add_c = [&](Index j) {
                    if (s.slot_row[j] == i) return;
                    s.slot_row[j] = static_cast<Index>(i);
                    s.slot_of[j] = static_cast<Index>(s.cols.size());
                    s.cols.push_back(j);
                    s.weight.push_back(Scalar(0));
                };
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) s.strong_of[g.s[k]] = static_cast<Index>(i);
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                    const auto j = g.s[k];
                    if (cf[j] == coarse_point) add_c(j);
                    else
                        for (auto m = g.s_ptr[j]; m < g.s_ptr[j + 1]; ++m)
                            if (cf[g.s[m]] == coarse_point) add_c(g.s[m]);
                }
                if (s.cols.empty()) return;
                auto in_hat_c = [&](Index j) { return s.slot_row[j] == i; };
                Scalar diag = Scalar(0);
                for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                    const auto j = ci[k];
                    const Scalar aij = v[k];
                    if (j == i) diag += aij;
                    else if (in_hat_c(j)) s.weight[s.slot_of[j]] += aij;
                    else if (s.strong_of[j] == i && cf[j] == fine_point) { // k = j ∈ F_i^s
                        const Scalar ajj = v[d[j]];
                        auto bar = [&](Scalar x) { return (x < Scalar(0)) != (ajj < Scalar(0)) ? x : Scalar(0); };
                        // One pass over row j: the denominator, and the (slot, ā_jl) of its
                        // entries in Ĉ_i (slot −1 for l = i) to distribute a_ij over.
                        Scalar denom = Scalar(0);
                        s.shares.clear();
                        for (auto l = rp[j]; l < rp[j + 1]; ++l) {
                            const auto c = ci[l];
                            if (c == i) {
                                const Scalar x = bar(v[l]);
                                denom += x;
                                s.shares.emplace_back(-1, x);
                            } else if (c != j && in_hat_c(c)) {
                                const Scalar x = bar(v[l]);
                                denom += x;
                                s.shares.emplace_back(s.slot_of[c], x);
                            }
                        }
                        if (denom == Scalar(0)) {
                            diag += aij;
                            continue;
                        }
                        const Scalar scale = aij / denom; // one division per neighbour, not per entry
                        for (const auto& [slot, x] : s.shares) {
                            if (slot < 0) diag += scale * x;
                            else s.weight[slot] += scale * x;
                        }
                    } else {
                        diag += aij; // weak, outside Ĉ_i
                    }
                }
                if (diag == Scalar(0)) return;
                for (std::size_t m = 0; m < s.cols.size(); ++m)
                    if (s.weight[m] != Scalar(0)) out.emplace_back(s.cols[m], -s.weight[m] / diag);
            });
    }
};

} // namespace sphaml::aml
