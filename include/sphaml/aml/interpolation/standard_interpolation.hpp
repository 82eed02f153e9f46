#pragma once
/// \file
/// The paper's interpolation, Eqs. (26)–(28): strong F neighbours' couplings are
/// distributed to the C points of C_i, weak couplings lumped into the diagonal.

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

/// Standard (Ruge–Stüben) interpolation with the ε test of Eq. (28).
///
/// For i ∈ F, C_i = C ∩ S_i, D_i^S = F ∩ S_i, D_i^W = the other neighbours, and
///   w_ij = −( a_ij + Σ_{m∈S_i^D} a_im a_mj / Σ_{k∈C_i} a_mk ) / ( a_ii + Σ_{n∈D_i^W ∪ (D_i^S∖S_i^D)} a_in )
/// (Eq. 27), where S_i^D ⊆ D_i^S holds the strong F neighbours m that are coupled to C_i
/// well enough to pass their coupling on (Eq. 28):
///   Σ_{l∈C_i} |a_ml| > ε · ( |a_im| / max_{k≠i} |a_ik| ) · max_{l≠m} |a_ml|,
/// i.e. the stronger the i–m coupling, the better m must be covered by C_i; a neighbour that
/// fails is lumped into the diagonal like a weak one. ε = 0 distributes every strong F
/// neighbour with any coupling to C_i (classical RS interpolation).
/// Rows of P sum to 1 wherever the rows of A sum to 0 (every coupling is either
/// interpolated or lumped). No symmetry of A is assumed.
struct standard_interpolation {
    /// Parameters of standard interpolation.
    struct params {
        /// ε, the paper's "strong dependency factor" (Table 4).
        double epsilon = 0.35;
        /// Optional truncation of weights below this fraction of the row's largest (0: off).
        double truncation = 0.0;
        /// At most this many weights per row, the largest kept (hypre's PMaxElmts; 0: no limit).
        int max_elements = 0;

        /// \throws invalid_parameter when ε is negative or not finite, truncation is outside [0, 1)
        ///         or max_elements < 0
        void validate() const
        {
            if (!(epsilon >= 0.0) || !math::isfinite(epsilon))
                throw invalid_parameter("standard_interpolation: epsilon = " + to_text(epsilon) +
                                        ", expected a finite value >= 0");
            detail::validate_truncation("standard_interpolation", truncation);
            detail::validate_max_elements("standard_interpolation", max_elements);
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
        const Scalar eps = static_cast<Scalar>(prm.epsilon);
        const std::size_t n = cf.size();

        // Per-thread scratch, indexed by fine point: the row that marked it strong, its slot in C_i.
        struct scratch {
            std::vector<Index> strong_of, slot_of;
            std::vector<Scalar> weight;
            std::vector<Index> cols;
        };
        auto make_scratch = [n] { return scratch{std::vector<Index>(n, Index(-1)), std::vector<Index>(n, Index(-1)), {}, {}}; };

        auto max_offdiag = [&](std::int64_t i) {
            Scalar m = Scalar(0);
            for (auto k = rp[i]; k < rp[i + 1]; ++k)
                if (ci[k] != i) m = std::max(m, math::abs(v[k]));
            return m;
        };

        return detail::assemble_prolongation<Scalar, Index>(
            cf, prm.truncation, prm.max_elements, make_scratch,
            [&](scratch& st, std::int64_t i, std::vector<std::pair<Index, Scalar>>& out) {
                scratch* s = &st;
                s->weight.clear();
                s->cols.clear();
                for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                    const auto j = g.s[k];
                    s->strong_of[j] = static_cast<Index>(i);
                    if (cf[j] == coarse_point) {
                        s->slot_of[j] = static_cast<Index>(s->cols.size());
                        s->cols.push_back(j);
                        s->weight.push_back(Scalar(0));
                    }
                }
                if (s->cols.empty()) return; // no strong C neighbour: nothing to interpolate from
                auto in_ci = [&](Index j) {
                    return s->strong_of[j] == i && cf[j] == coarse_point;
                };
                Scalar diag = Scalar(0);
                const Scalar row_max = max_offdiag(i);
                for (auto k = rp[i]; k < rp[i + 1]; ++k) {
                    const auto j = ci[k];
                    const Scalar aij = v[k];
                    if (j == i) diag += aij;
                    else if (in_ci(j)) s->weight[s->slot_of[j]] += aij;
                    else if (s->strong_of[j] == i) { // m = j ∈ D_i^S
                        Scalar sum_c = Scalar(0), sum_abs = Scalar(0), m_max = Scalar(0);
                        for (auto l = rp[j]; l < rp[j + 1]; ++l) {
                            if (ci[l] == j) continue;
                            m_max = std::max(m_max, math::abs(v[l]));
                            if (in_ci(ci[l])) {
                                sum_c += v[l];
                                sum_abs += math::abs(v[l]);
                            }
                        }
                        const bool distribute =
                            sum_c != Scalar(0) && sum_abs > eps * (math::abs(aij) / row_max) * m_max; // Eq. (28)
                        if (distribute) {
                            const Scalar scale = aij / sum_c; // one division per neighbour, not per entry
                            for (auto l = rp[j]; l < rp[j + 1]; ++l)
                                if (ci[l] != j && in_ci(ci[l])) s->weight[s->slot_of[ci[l]]] += scale * v[l];
                        } else {
                            diag += aij;
                        }
                    } else {
                        diag += aij; // D_i^W
                    }
                }
                if (diag == Scalar(0)) return;
                for (std::size_t m = 0; m < s->cols.size(); ++m)
                    out.emplace_back(s->cols[m], -s->weight[m] / diag); // Eq. (27)
            });
    }
};

} // namespace sphaml::aml
