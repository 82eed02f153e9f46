#pragma once
/// \file
/// Split and interpolation policies chosen at run time: one hierarchy type serves every
/// choice, so a tool or a downstream code that reads its method from a configuration file
/// compiles the hierarchy once instead of once per combination.

#include <string>

#include "../core/error.hpp"
#include "policies.hpp"
#include "interpolation/direct_interpolation.hpp"
#include "interpolation/extended_i_interpolation.hpp"
#include "interpolation/standard_interpolation.hpp"
#include "split/hmis_split.hpp"
#include "split/pmis_split.hpp"
#include "split/ruge_stueben_split.hpp"

namespace sphaml::aml {

/// Which splitting selectable_split runs: ruge_stueben_split, pmis_split or hmis_split.
enum class split_kind { ruge_stueben, pmis, hmis };
/// Which interpolation selectable_interpolation runs: standard_interpolation,
/// direct_interpolation or extended_i_interpolation.
enum class interpolation_kind { standard, direct, extended_i };

/// One of the splitting policies, by `params::kind`; each keeps its own params.
struct selectable_split {
    /// The chosen policy and the parameters of every policy (all are validated, the chosen one's
    /// are used).
    struct params {
        /// The policy that split() runs.
        split_kind kind = split_kind::ruge_stueben;
        /// Parameters of ruge_stueben_split.
        ruge_stueben_split::params ruge_stueben{};
        /// Parameters of pmis_split.
        pmis_split::params pmis{};
        /// Parameters of hmis_split.
        hmis_split::params hmis{};
        /// \throws invalid_parameter when a parameter of any of the policies is out of range
        void validate() const
        {
            ruge_stueben.validate();
            pmis.validate();
            hmis.validate();
        }
    };

    /// The splitting of the policy that prm.kind names.
    template <class Scalar, class Index>
    static cf_splitting split(const sparse::csr_matrix<Scalar, Index>& a, const strength_graph<Index>& g,
                              const params& prm)
    {
        switch (prm.kind) {
        case split_kind::ruge_stueben: return ruge_stueben_split::split(a, g, prm.ruge_stueben);
        case split_kind::pmis: return pmis_split::split(a, g, prm.pmis);
        case split_kind::hmis: return hmis_split::split(a, g, prm.hmis);
        }
        throw invalid_parameter("selectable_split: unknown kind " + std::to_string(static_cast<int>(prm.kind)));
    }
};

/// One of the interpolation policies, by `params::kind`; each keeps its own params.
struct selectable_interpolation {
    /// The chosen policy and the parameters of every policy (all are validated, the chosen one's
    /// are used).
    struct params {
        /// The policy that build() runs.
        interpolation_kind kind = interpolation_kind::standard;
        /// Parameters of standard_interpolation.
        standard_interpolation::params standard{};
        /// Parameters of direct_interpolation.
        direct_interpolation::params direct{};
        /// Parameters of extended_i_interpolation.
        extended_i_interpolation::params extended_i{};
        /// \throws invalid_parameter when a parameter of any of the policies is out of range
        void validate() const
        {
            standard.validate();
            direct.validate();
            extended_i.validate();
        }
    };

    /// The prolongation P of the policy that prm.kind names.
    template <class Scalar, class Index>
    static sparse::csr_matrix<Scalar, Index> build(const sparse::csr_matrix<Scalar, Index>& a,
                                                   const strength_graph<Index>& g, const cf_splitting& cf,
                                                   const params& prm)
    {
        switch (prm.kind) {
        case interpolation_kind::standard: return standard_interpolation::build(a, g, cf, prm.standard);
        case interpolation_kind::direct: return direct_interpolation::build(a, g, cf, prm.direct);
        case interpolation_kind::extended_i: return extended_i_interpolation::build(a, g, cf, prm.extended_i);
        }
        throw invalid_parameter("selectable_interpolation: unknown kind " +
                                std::to_string(static_cast<int>(prm.kind)));
    }
};

/// The paper's policies with both choices left to run time.
template <template <class, class> class Smoother>
struct selectable_policies : paper_policies {
    /// The splitting chosen by selectable_split::params::kind.
    using split = selectable_split;
    /// The interpolation chosen by selectable_interpolation::params::kind.
    using interpolation = selectable_interpolation;
    /// The smoother, Smoother<Scalar, Index>.
    template <class Scalar, class Index>
    using smoother = Smoother<Scalar, Index>;
};

} // namespace sphaml::aml
