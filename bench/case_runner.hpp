#pragma once
// One scene solved end to end for the command-line tools: particles → assembly → solve →
// errors, with the time of every phase. Library users do the same in a few lines (examples/).

#include <omp.h>
#include <sys/resource.h>

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <sphaml/sphaml.hpp>

#include "allocator_policy.hpp"
#include "json_writer.hpp"

// The facade every tool runs, compiled once in case_runner.cpp.
extern template class sphaml::solver::poisson_solver<double, std::int32_t>;

namespace sphaml_tools {

struct case_options {
    std::string case_name = "C1"; // C1, C2, smooth-k or two-materials
    double k2 = 1000.0;                   // two-materials: conductivity of the right half (the left's is 1)
    std::string conductivity = "harmonic"; // smooth-k, two-materials: harmonic, arithmetic, interface, fit or interface-fit
    int dim = 2; // 2: the paper's unit square, 3: the unit cube
    std::int64_t np = 64;
    double eta = 0.0;
    double kappa = 1.0;
    std::uint64_t seed = 1;
    std::string kernel = "quintic";
    std::string laplacian = "brookshaw"; // or lsq2
    std::string solver = "auto"; // auto: sphaml::poisson_solver picks the configuration
    // double; mixed (a float copy of A and a float hierarchy) or coarse-float (the finest level
    // in double, the coarse ones in float) inside the double Krylov method: auto, and the
    // AML-Krylov solvers with hybrid GS
    std::string precision = "double";
    int threads = 0; // 0: OpenMP's default
    double tol = 1e-8;
    int max_iter = 1000000;
    std::string criterion = "update";
    // AML (issue: the paper's Table 4 defaults)
    double theta = 0.25;
    double epsilon = 0.35;
    std::string cycle = "V";
    int nu1 = 2, nu2 = 2;
    std::string smoother = "auto"; // gs for aml (the paper's), sgs for aml-cg (symmetric)
    double omega = 0.8;            // damped Jacobi weight
    int max_levels = 30;
    std::string interpolation = "standard";
    bool second_pass = true;
    std::string rs_ties = "lowest-index"; // Ruge-Stueben tie-break: lowest-index or last-changed
    std::string split = "rs"; // rs (Ruge-Stueben, the paper's), pmis or hmis
    bool backward_post = false; // post-smoothing with the smoother's backward sweep
    int p_max = 0;              // at most this many interpolation weights per row (0: no limit)
    int aggressive_levels = 0;  // levels coarsened aggressively (hypre's agg_num_levels)
    int aggressive_p_max = 4;   // their multipass interpolation's weights per row (0: no limit)
};

struct case_result {
    case_options opt;
    int threads = 1;
    std::int64_t particles = 0, unknowns = 0, nnz = 0;
    double sparsity_percent = 0.0;
    sphaml::solver::solve_report report;
    std::optional<sphaml::aml::setup_report> setup; // AML solvers only
    int cycles = 0;
    double particles_s = 0.0, assemble_s = 0.0, neighbours_s = 0.0;
    sphaml::scene::discretization_error error;
    std::optional<double> psi_center, psi_center_exact;
    std::vector<double> psi; // solution at the unknowns
    bool setup_shared = false; // the hierarchy was built for an earlier right-hand side (setup_seconds 0)
};

inline sphaml::solver::stopping_criterion parse_criterion(const std::string& s)
{
    using sphaml::solver::stopping_criterion;
    if (s == "update") return stopping_criterion::update;
    if (s == "residual-change") return stopping_criterion::residual_change;
    if (s == "residual") return stopping_criterion::relative_residual;
    throw sphaml::invalid_parameter("criterion = '" + s + "', expected update, residual-change or residual");
}

/// Every AML smoother the tools accept.
inline const std::string smoother_names = "gs, gss, sgs, jacobi, l1-jacobi, chebyshev, mc-gs, mc-sgs, hybrid-gs or hybrid-sgs";

/// The smoother `auto` stands for: sgs for aml-cg (CG needs a symmetric cycle), or gs when
/// post-smoothing runs backward (symmetric too); gs otherwise (the paper's).
inline std::string resolved_smoother(const case_options& opt)
{
    if (opt.smoother != "auto") return opt.smoother;
    return opt.solver == "aml-cg" && !opt.backward_post ? "sgs" : "gs";
}

namespace detail {

using matrix_t = sphaml::sparse::csr_matrix<double, std::int32_t>;

inline sphaml::aml::cycle_type parse_cycle(const std::string& c)
{
    if (c == "V") return sphaml::aml::cycle_type::V;
    if (c == "W") return sphaml::aml::cycle_type::W;
    if (c == "F") return sphaml::aml::cycle_type::F;
    if (c == "K") return sphaml::aml::cycle_type::K;
    throw sphaml::invalid_parameter("cycle = '" + c + "', expected V, W, F or K");
}

inline sphaml::aml::split_kind parse_split(const std::string& s)
{
    if (s == "rs") return sphaml::aml::split_kind::ruge_stueben;
    if (s == "pmis") return sphaml::aml::split_kind::pmis;
    if (s == "hmis") return sphaml::aml::split_kind::hmis;
    throw sphaml::invalid_parameter("split = '" + s + "', expected rs, pmis or hmis");
}

inline sphaml::aml::interpolation_kind parse_interpolation(const std::string& s)
{
    if (s == "standard") return sphaml::aml::interpolation_kind::standard;
    if (s == "direct") return sphaml::aml::interpolation_kind::direct;
    if (s == "extended-i") return sphaml::aml::interpolation_kind::extended_i;
    throw sphaml::invalid_parameter("interpolation = '" + s + "', expected standard, direct or extended-i");
}

/// One right-hand side of a solve: b, and where its solution and result go.
struct solve_target {
    const std::vector<double>* b;
    std::vector<double>* psi;
    case_result* res;
};

/// Solves A psi = b for every target with the solver `opt` names, filling the report, setup and
/// cycles of each result: one setup (hierarchy) serves them all, paid by the first, whose
/// setup_seconds carries it; the others have setup_shared and setup_seconds 0 (defined in
/// case_runner.cpp: every solver configuration is compiled once, for all tools).
void solve_system(const case_options& opt, const matrix_t& a, const std::vector<solve_target>& targets);

/// A scene assembled once, ready for any number of solves.
template <int Dim>
struct basic_prepared_scene {
    sphaml::sph::particle_set<double, Dim> particles;
    sphaml::sph::linear_system<double, std::int32_t> sys;
    sphaml::scene::function_scene<double, Dim> scene{"", {}, {}};
    double particles_s = 0.0, assemble_s = 0.0;
};

template <int Dim, class Kernel, class Scene>
basic_prepared_scene<Dim> prepare_with(const case_options& opt, const Scene& scene)
{
    using namespace sphaml;
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    basic_prepared_scene<Dim> ps;
    stopwatch clock;
    ps.particles = sph::make_uniform_lattice<double, Dim>(opt.np);
    sph::apply_canonical_disorder(ps.particles, {opt.eta, opt.seed});
    ps.particles_s = clock.seconds();
    clock.restart();
    const auto treatment = sph::parse_conductivity_treatment(opt.conductivity);
    if (opt.laplacian == "brookshaw") {
        typename sph::brookshaw_laplacian<Kernel>::params prm;
        prm.kappa = opt.kappa;
        prm.conductivity = treatment;
        ps.sys = sph::assemble_poisson(ps.particles, scene, sph::brookshaw_laplacian<Kernel>(prm));
    } else if (opt.laplacian == "lsq2") {
        typename sph::least_squares_laplacian<Kernel>::params prm;
        prm.kappa = opt.kappa;
        prm.conductivity = treatment;
        ps.sys = sph::assemble_poisson(ps.particles, scene, sph::least_squares_laplacian<Kernel>(prm));
    } else {
        throw invalid_parameter("operator = '" + opt.laplacian + "', expected brookshaw or lsq2");
    }
    ps.assemble_s = clock.seconds();
    typename scene::function_scene<double, Dim>::function conductivity;
    if constexpr (scene::has_conductivity_member<Scene, double, Dim>)
        conductivity = [scene](const sph::point<double, Dim>& x) { return scene::conductivity_at(scene, x); };
    ps.scene = scene::function_scene<double, Dim>(
        scene.name(), [scene](const sph::point<double, Dim>& x) { return scene::source_at(scene, x); },
        [scene](const sph::point<double, Dim>& x) { return scene::boundary_value_at(scene, x); },
        [scene](const sph::point<double, Dim>& x) { return scene::exact_at(scene, x); }, conductivity);
    return ps;
}

template <int Dim, class Kernel>
basic_prepared_scene<Dim> prepare_kernel(const case_options& opt)
{
    if (opt.case_name == "C1") return prepare_with<Dim, Kernel>(opt, sphaml::scene::c1_polynomial<double, Dim>{});
    if (opt.case_name == "C2") return prepare_with<Dim, Kernel>(opt, sphaml::scene::c2_trigonometric<double, Dim>{});
    if (opt.case_name == "smooth-k")
        return prepare_with<Dim, Kernel>(opt, sphaml::scene::smooth_conductivity<double, Dim>{});
    if (opt.case_name == "two-materials")
        return prepare_with<Dim, Kernel>(opt, sphaml::scene::two_materials<double, Dim>(opt.k2));
    if (opt.case_name == "insulated") return prepare_with<Dim, Kernel>(opt, sphaml::scene::insulated_walls<double, Dim>{});
    if (opt.case_name == "heated-wall") return prepare_with<Dim, Kernel>(opt, sphaml::scene::heated_wall<double, Dim>{});
    if (opt.case_name == "insulated-box") return prepare_with<Dim, Kernel>(opt, sphaml::scene::insulated_box<double, Dim>{});
    throw sphaml::invalid_parameter("case = '" + opt.case_name +
                                    "', expected C1, C2, smooth-k, two-materials, insulated, heated-wall or insulated-box");
}

} // namespace detail

using detail::basic_prepared_scene;
/// The paper's 2D scenes, which the study and the stability sweeps prepare.
using prepared_scene = basic_prepared_scene<2>;

/// Particles and assembly of the scene `opt` describes (opt.dim is Dim's run-time echo).
template <int Dim = 2>
basic_prepared_scene<Dim> prepare_scene(const case_options& opt)
{
    if (opt.dim != Dim)
        throw sphaml::invalid_parameter("dim = " + std::to_string(opt.dim) + " given to a " + std::to_string(Dim) +
                                        "D preparation, expected " + std::to_string(Dim));
    if (opt.kernel == "quintic") return detail::prepare_kernel<Dim, sphaml::sph::quintic_spline<double, Dim>>(opt);
    if (opt.kernel == "wendland") return detail::prepare_kernel<Dim, sphaml::sph::wendland_c2<double, Dim>>(opt);
    if (opt.kernel == "cubic") return detail::prepare_kernel<Dim, sphaml::sph::cubic_spline<double, Dim>>(opt);
    throw sphaml::invalid_parameter("kernel = '" + opt.kernel + "', expected quintic, wendland or cubic");
}

/// Solves a prepared scene with the solver of `opt` and measures the error.
/// Whether two matrices are the same to the last bit: pattern and values.
inline bool same_matrix(const detail::matrix_t& x, const detail::matrix_t& y)
{
    return x.row_ptr() == y.row_ptr() && x.col_idx() == y.col_idx() && x.values() == y.values();
}

/// Scenes on one matrix (C1 and C2 on the same particles), solved with one setup: the first
/// scene's result carries the setup time, the others share it (case_result::setup_shared).
/// \throws invalid_parameter when a scene's matrix differs from the first one's
template <int Dim>
std::vector<case_result> solve_scenes(const std::vector<const basic_prepared_scene<Dim>*>& scenes,
                                      const case_options& opt)
{
    if (scenes.empty()) return {};
    const auto& a = scenes.front()->sys.matrix;
    for (std::size_t k = 1; k < scenes.size(); ++k) {
        const auto& m = scenes[k]->sys.matrix;
        if (!same_matrix(m, a))
            throw sphaml::invalid_parameter("solve_scenes: scene " + std::to_string(k) +
                                            "'s matrix differs from scene 0's; one setup serves one matrix");
    }
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    std::vector<case_result> results(scenes.size());
    std::vector<std::vector<double>> psis(scenes.size());
    std::vector<detail::solve_target> targets;
    for (std::size_t k = 0; k < scenes.size(); ++k) {
        const auto& ps = *scenes[k];
        case_result& res = results[k];
        res.opt = opt;
        res.threads = omp_get_max_threads();
        res.particles_s = ps.particles_s;
        res.assemble_s = ps.assemble_s;
        res.neighbours_s = ps.sys.neighbour_seconds;
        res.particles = static_cast<std::int64_t>(ps.particles.size());
        res.unknowns = ps.sys.unknowns();
        res.nnz = ps.sys.matrix.nonzeros();
        res.sparsity_percent = ps.sys.matrix.sparsity_percent();
        psis[k].assign(ps.sys.rhs.size(), 0.0);
        targets.push_back({&ps.sys.rhs, &psis[k], &res});
    }
    detail::solve_system(opt, a, targets);
    for (std::size_t k = 0; k < scenes.size(); ++k) {
        const auto& ps = *scenes[k];
        case_result& res = results[k];
        auto& psi = psis[k];
        ps.sys.remove_mean(psi); // a mean-zero Neumann problem: its solution up to the constant
        res.report.warnings = ps.sys.warnings; // as sphaml::solve passes the assembly's on
        res.error = sphaml::scene::measure_error(ps.particles, ps.sys, ps.scene, psi);
        for (std::size_t u = 0; u < ps.sys.particle_of_unknown.size(); ++u) {
            const auto p = ps.sys.particle_of_unknown[u];
            if (!ps.particles.is_sensor(p)) continue;
            std::array<double, Dim> centre;
            centre.fill(0.5);
            if (ps.particles.point(p) == centre) {
                res.psi_center = psi[u];
                res.psi_center_exact = sphaml::scene::exact_at(ps.scene, centre);
            }
        }
        res.psi = std::move(psi);
    }
    return results;
}

/// One scene, end to end from its assembled system.
template <int Dim>
case_result solve_scene(const basic_prepared_scene<Dim>& ps, const case_options& opt)
{
    return std::move(solve_scenes<Dim>({&ps}, opt).front());
}

/// One scene of either dimension, end to end.
case_result run_case(const case_options& opt);

// The two dimensions' preparations and solves, and the facade, are compiled once in
// case_runner.cpp (the tools' largest instantiations) rather than in every tool.
extern template basic_prepared_scene<2> prepare_scene<2>(const case_options&);
extern template basic_prepared_scene<3> prepare_scene<3>(const case_options&);
extern template case_result solve_scene<2>(const basic_prepared_scene<2>&, const case_options&);
extern template case_result solve_scene<3>(const basic_prepared_scene<3>&, const case_options&);
extern template std::vector<case_result> solve_scenes<2>(const std::vector<const basic_prepared_scene<2>*>&,
                                                         const case_options&);
extern template std::vector<case_result> solve_scenes<3>(const std::vector<const basic_prepared_scene<3>*>&,
                                                         const case_options&);

/// Whether the case has Neumann walls (insulated or heated).
inline bool has_neumann_walls(const std::string& case_name)
{
    return case_name == "insulated" || case_name == "heated-wall" || case_name == "insulated-box";
}

/// Whether the case's equation carries a conductivity (the heat-conduction scenes).
inline bool has_conductivity(const std::string& case_name)
{
    return case_name == "smooth-k" || case_name == "two-materials";
}

/// Throws the library's own invalid_parameter for any solver or AML option out of range,
/// before a tool opens an output file (each check is the params' validate() of the library).
inline void validate_solver_options(const case_options& opt)
{
    using namespace sphaml;
    solver::stopping_params sp;
    sp.tolerance = opt.tol;
    sp.max_iterations = opt.max_iter;
    sp.validate();
    (void)parse_criterion(opt.criterion);
    aml::hierarchy<double, std::int32_t, aml::selectable_policies<smoother::damped_jacobi>>::params hp;
    hp.strength.theta = opt.theta;
    hp.interpolation.standard.epsilon = opt.epsilon;
    hp.interpolation.standard.max_elements = opt.p_max;
    hp.max_levels = opt.max_levels;
    hp.aggressive_levels = opt.aggressive_levels;
    hp.aggressive_interpolation.max_elements = opt.aggressive_p_max;
    hp.smoother.omega = opt.omega;
    hp.validate();
    (void)detail::parse_cycle(opt.cycle);
    aml::cycle_params{aml::cycle_type::V, opt.nu1, opt.nu2}.validate();
    if (opt.precision != "double" && opt.precision != "mixed" && opt.precision != "coarse-float")
        throw invalid_parameter("precision = '" + opt.precision + "', expected double, mixed or coarse-float");
    if (opt.precision != "double" && opt.solver != "auto" && opt.solver != "aml-cg" && opt.solver != "aml-gmres" &&
        opt.solver != "aml-bicgstab")
        throw invalid_parameter("precision = '" + opt.precision + "' with solver = '" + opt.solver +
                                "': a float hierarchy needs an outer Krylov method in double (auto, aml-cg, "
                                "aml-gmres or aml-bicgstab)");
    if (opt.cycle == "K" && opt.solver != "aml" && opt.solver != "aml-gmres")
        throw invalid_parameter("cycle = 'K' with solver = '" + opt.solver +
                                "': the K-cycle is not a fixed linear operator, so it only runs as the stand-alone "
                                "AML iteration (--solver aml) or inside flexible GMRES (--solver aml-gmres)");
    const std::string sm = resolved_smoother(opt);
    if (opt.precision != "double" && opt.solver != "auto" && sm != "hybrid-gs" && sm != "hybrid-sgs")
        throw invalid_parameter("precision = '" + opt.precision + "' with smoother '" + sm +
                                "': the float levels are built for hybrid-gs and hybrid-sgs");
    if (opt.backward_post && sm != "gs" && sm != "mc-gs" && sm != "mc-sgs" && sm != "hybrid-gs" && sm != "hybrid-sgs")
        throw invalid_parameter("backward_post needs a smoother with a backward sweep (gs, mc-gs, mc-sgs, hybrid-gs or "
                                "hybrid-sgs), got '" + sm + "'");
    (void)detail::parse_split(opt.split);
    (void)detail::parse_interpolation(opt.interpolation);
    const auto treatment = sphaml::sph::parse_conductivity_treatment(opt.conductivity);
    if ((treatment == sph::conductivity_treatment::gradient_fit || treatment == sph::conductivity_treatment::interface_fit) &&
        opt.laplacian != "lsq2" && has_conductivity(opt.case_name))
        throw invalid_parameter("conductivity = '" + opt.conductivity + "' with operator = '" + opt.laplacian +
                                "': the fits belong to the least-squares operator (--operator lsq2)");
    if (treatment == sph::conductivity_treatment::interface_fit && opt.case_name == "smooth-k")
        throw invalid_parameter("conductivity = 'interface-fit' with case = 'smooth-k': the interface fit is for "
                                "materials (two-materials), a smooth k takes fit or harmonic");
    if (opt.case_name == "two-materials") (void)sphaml::scene::two_materials<double, 2>(opt.k2);
}

/// Peak resident memory of this process so far (Linux reports ru_maxrss in KiB).
inline double peak_rss_mb()
{
    rusage u{};
    getrusage(RUSAGE_SELF, &u);
    return static_cast<double>(u.ru_maxrss) / 1024.0;
}

inline json_object to_json(const case_result& r)
{
    json_object j;
    j.add("case", r.opt.case_name).add("operator", r.opt.laplacian).add("np", r.opt.np).add("eta", r.opt.eta).add("kappa", r.opt.kappa)
        .add("seed", static_cast<std::int64_t>(r.opt.seed)).add("kernel", r.opt.kernel).add("dim", r.opt.dim)
        .add("particles", r.particles).add("n", r.unknowns).add("nnz", r.nnz)
        .add("sparsity_percent", r.sparsity_percent).add("solver", r.opt.solver).add("threads", r.threads)
        .add("criterion", r.opt.criterion).add("tol", r.opt.tol)
        .add("status", sphaml::solver::to_string(r.report.status)).add("iterations", r.report.iterations)
        .add("final_measure", r.report.final_measure)
        .add("particles_s", r.particles_s).add("assemble_s", r.assemble_s)
        .add("neighbours_s", r.neighbours_s)
        .add("setup_s", r.report.setup_seconds).add("solve_s", r.report.solve_seconds)
        .add("rel_residual", r.report.relative_residual)
        .add("linf_error", r.error.linf).add("l2_error", r.error.l2).add("sensor_linf_error", r.error.sensor_linf);
    j.add("convergence_factor", r.report.convergence_factor).add("residual_reduction", r.report.residual_reduction);
    if (!r.report.warnings.empty()) j.add("warnings", r.report.warnings);
    if (has_conductivity(r.opt.case_name)) {
        j.add("conductivity", r.opt.conductivity);
        if (r.opt.case_name == "two-materials") j.add("k2", r.opt.k2);
    }
    if (r.opt.solver == "auto")
        j.add("configuration", r.report.configuration).add("configuration_reason", r.report.configuration_reason);
    j.add("precision", r.opt.precision);
    if (r.setup) {
        if (r.opt.solver != "auto") // auto's hierarchy is its configuration's, named above
            j.add("theta", r.opt.theta).add("epsilon", r.opt.epsilon).add("cycle", r.opt.cycle).add("nu1", r.opt.nu1)
                .add("nu2", r.opt.nu2).add("smoother", resolved_smoother(r.opt)).add("omega", r.opt.omega)
                .add("interpolation", r.opt.interpolation).add("split", r.opt.split).add("second_pass", r.opt.second_pass)
                .add("rs_ties", r.opt.rs_ties).add("backward_post", r.opt.backward_post).add("p_max", r.opt.p_max)
                .add("max_levels", r.opt.max_levels).add("aggressive_levels", r.opt.aggressive_levels)
                .add("aggressive_p_max", r.opt.aggressive_p_max);
        j.add("levels", static_cast<int>(r.setup->levels.size()))
            .add("grid_complexity", r.setup->grid_complexity)
            .add("operator_complexity", r.setup->operator_complexity)
            .add("coarse_solver", r.setup->coarse_solver).add("cycles", r.cycles);
    }
    if (r.setup && r.opt.solver != "auto") {
        const auto& ph = r.setup->phases;
        j.add("setup_strength_s", ph.strength).add("setup_split_s", ph.split)
            .add("setup_interpolation_s", ph.interpolation).add("setup_galerkin_s", ph.galerkin)
            .add("setup_smoother_s", ph.smoother).add("setup_coarse_s", ph.coarse)
            .add("setup_narrowing_s", ph.narrowing);
        std::vector<double> rows;
        for (const auto& l : r.setup->levels) rows.push_back(static_cast<double>(l.rows));
        j.add("level_rows", rows);
    }
    j.add("history", r.report.history);
    if (!r.report.residual_history.empty()) j.add("residual_history", r.report.residual_history);
    if (r.psi_center) j.add("psi_center", *r.psi_center).add("psi_center_exact", *r.psi_center_exact);
    else j.add_null("psi_center").add_null("psi_center_exact");
    if (!r.report.converged() || !r.report.message.empty()) j.add("message", r.report.message);
    j.add("peak_rss_mb", peak_rss_mb());
    j.add("malloc", malloc_mode());
    return j;
}

} // namespace sphaml_tools
