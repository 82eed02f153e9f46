// The tools' shared instantiations, compiled once: every solver configuration of
// solve_system, the scene preparations and solves of both dimensions, and the facade.

#include "case_runner.hpp"

template class sphaml::solver::poisson_solver<double, std::int32_t>;

namespace sphaml_tools {

template basic_prepared_scene<2> prepare_scene<2>(const case_options&);
template basic_prepared_scene<3> prepare_scene<3>(const case_options&);
template case_result solve_scene<2>(const basic_prepared_scene<2>&, const case_options&);
template case_result solve_scene<3>(const basic_prepared_scene<3>&, const case_options&);
template std::vector<case_result> solve_scenes<2>(const std::vector<const basic_prepared_scene<2>*>&,
                                                  const case_options&);
template std::vector<case_result> solve_scenes<3>(const std::vector<const basic_prepared_scene<3>*>&,
                                                  const case_options&);

/// One scene of either dimension, end to end.
case_result run_case(const case_options& opt)
{
    if (opt.dim == 2) return solve_scene(prepare_scene<2>(opt), opt);
    if (opt.dim == 3) return solve_scene(prepare_scene<3>(opt), opt);
    throw sphaml::invalid_parameter("dim = " + std::to_string(opt.dim) + ", expected 2 or 3");
}

namespace detail {

/// The setup's share of target k: the first right-hand side pays it, the others share it.
void share_setup(std::size_t k, case_result& res, double setup_seconds)
{
    res.setup_shared = k > 0;
    res.report.setup_seconds = k > 0 ? 0.0 : setup_seconds;
}

/// The Krylov solvers with one AML cycle as right preconditioner (CG: a symmetric cycle), for
/// each right-hand side in turn.
template <class Preconditioner, class Flexible>
void solve_krylov(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets,
                  double setup_seconds, const Preconditioner& m, const Flexible& flexible)
{
    using namespace sphaml;
    for (std::size_t k = 0; k < targets.size(); ++k) {
        const auto& b = *targets[k].b;
        auto& psi = *targets[k].psi;
        auto& res = *targets[k].res;
        auto krylov = [&](auto params, auto solve, int cycles_per_iteration, int extra_cycles) {
            params.stopping.tolerance = opt.tol;
            params.stopping.max_iterations = opt.max_iter;
            res.report = solve(params);
            share_setup(k, res, setup_seconds);
            res.cycles = cycles_per_iteration * res.report.iterations + extra_cycles;
        };
        if (opt.solver == "aml-gmres") // flexible GMRES: the same cycle for V, W and F, and the K-cycle too
            krylov(solver::gmres_params{}, [&](const auto& p) { return solver::gmres(a, b, psi, flexible, p); }, 1, 0);
        else if (opt.solver == "aml-bicgstab")
            krylov(solver::bicgstab_params{}, [&](const auto& p) { return solver::bicgstab(a, b, psi, m, p); }, 2, 0);
        else
            krylov(solver::cg_params{}, [&](const auto& p) { return solver::conjugate_gradient(a, b, psi, m, p); }, 1,
                   1);
    }
}

/// The solve of a built hierarchy: AML cycles, or a Krylov method preconditioned by them; a
/// hierarchy in float preconditions the double Krylov method through rounded r and widened z.
template <class Hierarchy>
void solve_with(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets,
                const Hierarchy& h, const sphaml::aml::cycle_params& cp, double setup_seconds)
{
    using namespace sphaml;
    for (const auto& t : targets) {
        t.res->setup = h.report();
        t.res->setup->seconds = setup_seconds;
    }
    if constexpr (std::is_same_v<typename Hierarchy::matrix::scalar_type, double>) {
        if (opt.solver == "aml") {
            solver::aml_solve_params sp;
            sp.cycle = cp;
            sp.stopping.tolerance = opt.tol;
            sp.stopping.max_iterations = opt.max_iter;
            sp.stopping.criterion = parse_criterion(opt.criterion);
            for (std::size_t k = 0; k < targets.size(); ++k) {
                auto& res = *targets[k].res;
                res.report = solver::aml_solve(h, *targets[k].b, *targets[k].psi, sp);
                share_setup(k, res, setup_seconds);
                res.cycles = res.report.iterations;
            }
            return;
        }
        solve_krylov(opt, a, targets, setup_seconds, solver::aml_preconditioner<Hierarchy>{h, cp},
                     solver::flexible_aml_preconditioner<Hierarchy>{h, cp});
    } else {
        const solver::mixed_precision_preconditioner<Hierarchy> m(h, cp);
        solve_krylov(opt, a, targets, setup_seconds, m, m);
    }
}

template <class Policies>
void solve_aml(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets)
{
    using namespace sphaml;
    using hierarchy_t = aml::hierarchy<double, std::int32_t, Policies>;
    typename hierarchy_t::params hp;
    hp.strength.theta = opt.theta;
    hp.interpolation.kind = parse_interpolation(opt.interpolation);
    hp.interpolation.standard.epsilon = opt.epsilon;
    hp.interpolation.standard.max_elements = opt.p_max;
    hp.interpolation.direct.max_elements = opt.p_max;
    hp.interpolation.extended_i.max_elements = opt.p_max;
    hp.split.kind = parse_split(opt.split);
    hp.split.ruge_stueben.second_pass = opt.second_pass;
    hp.split.ruge_stueben.ties = opt.rs_ties == "last-changed" ? aml::ruge_stueben_split::tie_break::last_changed
                                                               : aml::ruge_stueben_split::tie_break::lowest_index;
    hp.max_levels = opt.max_levels;
    hp.aggressive_levels = opt.aggressive_levels;
    hp.aggressive_interpolation.max_elements = opt.aggressive_p_max;
    using smoother_t = typename hierarchy_t::smoother_type;
    if constexpr (std::is_same_v<smoother_t, smoother::damped_jacobi<double, std::int32_t>>)
        hp.smoother.omega = opt.omega;
    if constexpr (std::is_same_v<smoother_t, smoother::multicolour_gauss_seidel<double, std::int32_t>> ||
                  std::is_same_v<smoother_t, smoother::hybrid_gauss_seidel<double, std::int32_t>>)
        hp.smoother.symmetric = opt.smoother == "mc-sgs" || opt.smoother == "hybrid-sgs";
    // Conjugate gradients refuses a non-symmetric A before the first cycle, so there the
    // Gauss–Seidel smoothers may take their residual by scattering along the updated rows.
    if constexpr (std::is_same_v<smoother_t, smoother::gauss_seidel<double, std::int32_t>> ||
                  std::is_same_v<smoother_t, smoother::hybrid_gauss_seidel<double, std::int32_t>>)
        hp.smoother.symmetric_matrix = opt.solver == "aml-cg";
    const aml::cycle_params cp{parse_cycle(opt.cycle), opt.nu1, opt.nu2, opt.backward_post};
    if (opt.precision == "double") {
        const hierarchy_t h(a, hp);
        solve_with(opt, a, targets, h, cp, h.report().seconds);
        return;
    }
    if constexpr (std::is_same_v<smoother_t, smoother::hybrid_gauss_seidel<double, std::int32_t>>) {
        using float_hierarchy = aml::hierarchy<float, std::int32_t, Policies>;
        typename float_hierarchy::smoother_type::params float_smoother;
        float_smoother.symmetric = hp.smoother.symmetric;
        float_smoother.symmetric_matrix = hp.smoother.symmetric_matrix;
        if (opt.precision == "coarse-float") {
            hierarchy_t h(a, hp);
            h.template narrow_coarse_levels<float>(float_smoother);
            solve_with(opt, a, targets, h, cp, h.report().seconds);
        } else { // mixed: a float copy of A, the whole setup in float
            sphaml::stopwatch clock;
            const auto single = sparse::precision_cast<float>(a);
            typename float_hierarchy::params fp;
            fp.strength = hp.strength;
            fp.split = hp.split;
            fp.interpolation = hp.interpolation;
            fp.smoother = float_smoother;
            fp.aggressive_interpolation = hp.aggressive_interpolation;
            fp.aggressive_levels = hp.aggressive_levels;
            fp.max_levels = hp.max_levels;
            const float_hierarchy h(single, fp);
            solve_with(opt, a, targets, h, cp, clock.seconds());
        }
    } else {
        throw invalid_parameter("precision = '" + opt.precision + "' with smoother '" + opt.smoother +
                                "': the float levels are built for hybrid-gs and hybrid-sgs");
    }
}

template <template <class, class> class Smoother>
void solve_aml_smoother(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets)
{
    solve_aml<sphaml::aml::selectable_policies<Smoother>>(opt, a, targets);
}

void solve_system(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets)
{
    using namespace sphaml;
    if (opt.solver == "gs" || opt.solver == "gss") { // no setup to share
        solver::single_level_params slp;
        slp.stopping.tolerance = opt.tol;
        slp.stopping.max_iterations = opt.max_iter;
        slp.stopping.criterion = parse_criterion(opt.criterion);
        for (const auto& t : targets)
            t.res->report = opt.solver == "gs"
                                ? solver::single_level_solve<smoother::gauss_seidel>(a, *t.b, *t.psi, slp)
                                : solver::single_level_solve<smoother::gauss_seidel_silva>(a, *t.b, *t.psi, slp);
        return;
    }
    if (opt.solver == "auto") {
        solver::poisson_solver_options po;
        po.tolerance = opt.tol;
        po.max_iterations = opt.max_iter;
        po.precision = opt.precision == "mixed"          ? solver::precision_mode::mixed
                       : opt.precision == "coarse-float" ? solver::precision_mode::coarse_float
                                                         : solver::precision_mode::full;
        const solver::poisson_solver<double, std::int32_t> s(a, po);
        for (std::size_t k = 0; k < targets.size(); ++k) {
            auto& res = *targets[k].res;
            res.report = s.solve(*targets[k].b, *targets[k].psi);
            share_setup(k, res, res.report.setup_seconds);
            if (s.setup().levels.size() > 0) res.setup = s.setup();
            // CG applies one cycle before its first iteration; GMRES and the paper's AML one each.
            const bool cg =
                s.chosen() == solver::configuration::lattice_cg || s.chosen() == solver::configuration::fast_cg;
            res.cycles = res.report.iterations + (cg ? 1 : 0);
        }
        return;
    }
    if (opt.solver != "aml" && opt.solver != "aml-cg" && opt.solver != "aml-gmres" && opt.solver != "aml-bicgstab")
        throw invalid_parameter("solver = '" + opt.solver +
                                "', expected auto, gs, gss, aml, aml-cg, aml-gmres or aml-bicgstab");
    const std::string sm = resolved_smoother(opt);
    if (sm == "gs") solve_aml_smoother<smoother::gauss_seidel>(opt, a, targets);
    else if (sm == "gss") solve_aml_smoother<smoother::gauss_seidel_silva>(opt, a, targets);
    else if (sm == "sgs") solve_aml_smoother<smoother::symmetric_gauss_seidel>(opt, a, targets);
    else if (sm == "jacobi") solve_aml_smoother<smoother::damped_jacobi>(opt, a, targets);
    else if (sm == "l1-jacobi") solve_aml_smoother<smoother::l1_jacobi>(opt, a, targets);
    else if (sm == "chebyshev") solve_aml_smoother<smoother::chebyshev>(opt, a, targets);
    else if (sm == "mc-gs" || sm == "mc-sgs") solve_aml_smoother<smoother::multicolour_gauss_seidel>(opt, a, targets);
    else if (sm == "hybrid-gs" || sm == "hybrid-sgs") solve_aml_smoother<smoother::hybrid_gauss_seidel>(opt, a, targets);
    else throw invalid_parameter("smoother = '" + sm + "', expected " + smoother_names);
}

} // namespace detail

} // namespace sphaml_tools
