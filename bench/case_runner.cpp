// The tools' shared instantiations, compiled once: every solver configuration of
// solve_system, the scene preparations and solves of both dimensions, and the facade.

#include "case_runner.hpp"

template class sphaml::solver::poisson_solver<double, std::int32_t>;

namespace sphaml_tools {

template basic_prepared_scene<2> prepare_scene<2>(const case_options&);
template basic_prepared_scene<3> prepare_scene<3>(const case_options&);
template case_result solve_scene<2>(const basic_prepared_scene<2>&, const case_options&);
template case_result solve_scene<3>(const basic_prepared_scene<3>&, const case_options&);

/// One scene of either dimension, end to end.
case_result run_case(const case_options& opt)
{
    if (opt.dim == 2) return solve_scene(prepare_scene<2>(opt), opt);
    if (opt.dim == 3) return solve_scene(prepare_scene<3>(opt), opt);
    throw sphaml::invalid_parameter("dim = " + std::to_string(opt.dim) + ", expected 2 or 3");
}

namespace detail {

template <class Policies>
void solve_aml(const case_options& opt, const matrix_t& a, const std::vector<double>& b, std::vector<double>& psi,
               case_result& res)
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
    hierarchy_t h(a, hp);
    if (opt.precision == "coarse-float") {
        if constexpr (std::is_same_v<smoother_t, smoother::hybrid_gauss_seidel<double, std::int32_t>>) {
            typename Policies::template smoother<float, std::int32_t>::params coarse_smoother;
            coarse_smoother.symmetric = hp.smoother.symmetric;
            coarse_smoother.symmetric_matrix = hp.smoother.symmetric_matrix;
            h.template narrow_coarse_levels<float>(coarse_smoother);
        } else {
            throw invalid_parameter("precision = 'coarse-float' with smoother '" + opt.smoother +
                                    "': the float coarse levels are built for hybrid-gs and hybrid-sgs");
        }
    }
    res.setup = h.report();
    const aml::cycle_params cp{parse_cycle(opt.cycle), opt.nu1, opt.nu2, opt.backward_post};
    if (opt.solver == "aml") {
        solver::aml_solve_params sp;
        sp.cycle = cp;
        sp.stopping.tolerance = opt.tol;
        sp.stopping.max_iterations = opt.max_iter;
        sp.stopping.criterion = parse_criterion(opt.criterion);
        res.report = solver::aml_solve(h, b, psi, sp);
        res.cycles = res.report.iterations;
        return;
    }
    // The Krylov solvers: one AML cycle as right preconditioner (CG: symmetric smoother).
    const solver::aml_preconditioner<hierarchy_t> m{h, cp};
    auto krylov = [&](auto params, auto solve, int cycles_per_iteration, int extra_cycles) {
        params.stopping.tolerance = opt.tol;
        params.stopping.max_iterations = opt.max_iter;
        res.report = solve(params);
        res.report.setup_seconds = h.report().seconds;
        res.cycles = cycles_per_iteration * res.report.iterations + extra_cycles;
    };
    if (opt.solver == "aml-gmres") // flexible GMRES: the same cycle for V, W and F, and the K-cycle too
        krylov(solver::gmres_params{},
               [&](const auto& p) {
                   return solver::gmres(a, b, psi, solver::flexible_aml_preconditioner<hierarchy_t>{h, cp}, p);
               },
               1, 0);
    else if (opt.solver == "aml-bicgstab")
        krylov(solver::bicgstab_params{}, [&](const auto& p) { return solver::bicgstab(a, b, psi, m, p); }, 2, 0);
    else
        krylov(solver::cg_params{}, [&](const auto& p) { return solver::conjugate_gradient(a, b, psi, m, p); }, 1, 1);
}

template <template <class, class> class Smoother>
void solve_aml_smoother(const case_options& opt, const matrix_t& a, const std::vector<double>& b,
                        std::vector<double>& psi, case_result& res)
{
    solve_aml<sphaml::aml::selectable_policies<Smoother>>(opt, a, b, psi, res);
}

void solve_system(const case_options& opt, const matrix_t& a, const std::vector<double>& b,
                         std::vector<double>& psi, case_result& res)
{
    using namespace sphaml;
    if (opt.solver == "gs" || opt.solver == "gss") {
        solver::single_level_params slp;
        slp.stopping.tolerance = opt.tol;
        slp.stopping.max_iterations = opt.max_iter;
        slp.stopping.criterion = parse_criterion(opt.criterion);
        res.report = opt.solver == "gs"
                         ? solver::single_level_solve<smoother::gauss_seidel>(a, b, psi, slp)
                         : solver::single_level_solve<smoother::gauss_seidel_silva>(a, b, psi, slp);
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
        res.report = s.solve(b, psi);
        if (s.setup().levels.size() > 0) res.setup = s.setup();
        // CG applies one cycle before its first iteration; GMRES and the paper's AML one each.
        const bool cg = s.chosen() == solver::configuration::lattice_cg || s.chosen() == solver::configuration::fast_cg;
        res.cycles = res.report.iterations + (cg ? 1 : 0);
        return;
    }
    if (opt.solver != "aml" && opt.solver != "aml-cg" && opt.solver != "aml-gmres" && opt.solver != "aml-bicgstab")
        throw invalid_parameter("solver = '" + opt.solver +
                                "', expected auto, gs, gss, aml, aml-cg, aml-gmres or aml-bicgstab");
    const std::string sm = resolved_smoother(opt);
    if (sm == "gs") solve_aml_smoother<smoother::gauss_seidel>(opt, a, b, psi, res);
    else if (sm == "gss") solve_aml_smoother<smoother::gauss_seidel_silva>(opt, a, b, psi, res);
    else if (sm == "sgs") solve_aml_smoother<smoother::symmetric_gauss_seidel>(opt, a, b, psi, res);
    else if (sm == "jacobi") solve_aml_smoother<smoother::damped_jacobi>(opt, a, b, psi, res);
    else if (sm == "l1-jacobi") solve_aml_smoother<smoother::l1_jacobi>(opt, a, b, psi, res);
    else if (sm == "chebyshev") solve_aml_smoother<smoother::chebyshev>(opt, a, b, psi, res);
    else if (sm == "mc-gs" || sm == "mc-sgs") solve_aml_smoother<smoother::multicolour_gauss_seidel>(opt, a, b, psi, res);
    else if (sm == "hybrid-gs" || sm == "hybrid-sgs") solve_aml_smoother<smoother::hybrid_gauss_seidel>(opt, a, b, psi, res);
    else throw invalid_parameter("smoother = '" + sm + "', expected " + smoother_names);
}

} // namespace detail

} // namespace sphaml_tools
