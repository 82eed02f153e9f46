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

enum class split_kind { ruge_stueben, pmis, hmis };
enum class interpolation_kind { standard, direct, extended_i };

/// One of the splitting policies, by `params::kind`; each keeps its own params.
struct selectable_split {
    struct params {
        split_kind kind = split_kind::ruge_stueben;
        ruge_stueben_split::params ruge_stueben{};
        pmis_split::params pmis{};
        hmis_split::params hmis{};
        void validate() const
        {
            ruge_stueben.validate();
            pmis.validate();
            hmis.validate();
        }
    };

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
    struct params {
        interpolation_kind kind = interpolation_kind::standard;
        standard_interpolation::params standard{};
        direct_interpolation::params direct{};
        extended_i_interpolation::params extended_i{};
        void validate() const
        {
            standard.validate();
            direct.validate();
            extended_i.validate();
        }
    };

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
    using split = selectable_split;
    using interpolation = selectable_interpolation;
    template <class Scalar, class Index>
    using smoother = Smoother<Scalar, Index>;
};

} // namespace sphaml::aml
