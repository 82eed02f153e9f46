#pragma once
// One scene solved end to end for the command-line tools: particles → assembly → solve →
// errors, with the time of every phase. Library users do the same in a few lines (examples/).

#include <omp.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <sphaml/sphaml.hpp>

#include "json_writer.hpp"

namespace sphaml_tools {

struct case_options {
    std::string case_name = "C1";
    std::int64_t np = 64;
    double eta = 0.0;
    double kappa = 1.0;
    std::uint64_t seed = 1;
    std::string kernel = "quintic";
    std::string solver = "gs";
    int threads = 0; // 0: OpenMP's default
    double tol = 1e-8;
    int max_iter = 1000000;
    std::string criterion = "update";
};

struct case_result {
    case_options opt;
    int threads = 1;
    std::int64_t particles = 0, unknowns = 0, nnz = 0;
    double sparsity_percent = 0.0;
    sphaml::solver::solve_report report;
    double particles_s = 0.0, assemble_s = 0.0;
    sphaml::scene::discretization_error error;
    std::optional<double> psi_center, psi_center_exact;
    std::vector<double> psi; // solution at the unknowns
};

inline sphaml::solver::stopping_criterion parse_criterion(const std::string& s)
{
    using sphaml::solver::stopping_criterion;
    if (s == "update") return stopping_criterion::update;
    if (s == "residual-change") return stopping_criterion::residual_change;
    if (s == "residual") return stopping_criterion::relative_residual;
    throw sphaml::invalid_parameter("criterion = '" + s + "', expected update, residual-change or residual");
}

namespace detail {

template <class Kernel, class Scene>
case_result run_with(const case_options& opt, const Scene& scene)
{
    using namespace sphaml;
    case_result res;
    res.opt = opt;
    if (opt.threads > 0) omp_set_num_threads(opt.threads);
    res.threads = omp_get_max_threads();

    stopwatch clock;
    auto particles = sph::make_uniform_lattice<double>(opt.np);
    sph::apply_canonical_disorder(particles, {opt.eta, opt.seed});
    res.particles_s = clock.seconds();

    clock.restart();
    sph::brookshaw_laplacian<Kernel> laplacian({opt.kappa, 0.0});
    auto sys = sph::assemble_poisson(particles, scene, laplacian);
    res.assemble_s = clock.seconds();
    res.particles = static_cast<std::int64_t>(particles.size());
    res.unknowns = sys.unknowns();
    res.nnz = sys.matrix.nonzeros();
    res.sparsity_percent = sys.matrix.sparsity_percent();

    solver::single_level_params slp;
    slp.stopping.tolerance = opt.tol;
    slp.stopping.max_iterations = opt.max_iter;
    slp.stopping.criterion = parse_criterion(opt.criterion);
    std::vector<double> psi(sys.rhs.size(), 0.0);
    if (opt.solver == "gs")
        res.report = solver::single_level_solve<smoother::gauss_seidel>(sys.matrix, sys.rhs, psi, slp);
    else if (opt.solver == "gss")
        res.report = solver::single_level_solve<smoother::gauss_seidel_silva>(sys.matrix, sys.rhs, psi, slp);
    else
        throw invalid_parameter("solver = '" + opt.solver + "', expected gs or gss");

    res.error = scene::measure_error(particles, sys, scene, psi);
    for (std::size_t k = 0; k < sys.particle_of_unknown.size(); ++k) {
        const auto p = sys.particle_of_unknown[k];
        if (particles.is_sensor(p) && particles.x()[p] == 0.5 && particles.y()[p] == 0.5) {
            res.psi_center = psi[k];
            res.psi_center_exact = scene.exact(0.5, 0.5);
        }
    }
    res.psi = std::move(psi);
    return res;
}

template <class Kernel>
case_result run_kernel(const case_options& opt)
{
    if (opt.case_name == "C1") return run_with<Kernel>(opt, sphaml::scene::c1_polynomial<double>{});
    if (opt.case_name == "C2") return run_with<Kernel>(opt, sphaml::scene::c2_trigonometric<double>{});
    throw sphaml::invalid_parameter("case = '" + opt.case_name + "', expected C1 or C2");
}

} // namespace detail

inline case_result run_case(const case_options& opt)
{
    if (opt.kernel == "quintic") return detail::run_kernel<sphaml::sph::quintic_spline<2, double>>(opt);
    if (opt.kernel == "wendland") return detail::run_kernel<sphaml::sph::wendland_c2<2, double>>(opt);
    if (opt.kernel == "cubic") return detail::run_kernel<sphaml::sph::cubic_spline<2, double>>(opt);
    throw sphaml::invalid_parameter("kernel = '" + opt.kernel + "', expected quintic, wendland or cubic");
}

inline json_object to_json(const case_result& r)
{
    json_object j;
    j.add("case", r.opt.case_name).add("np", r.opt.np).add("eta", r.opt.eta).add("kappa", r.opt.kappa)
        .add("seed", static_cast<std::int64_t>(r.opt.seed)).add("kernel", r.opt.kernel)
        .add("particles", r.particles).add("n", r.unknowns).add("nnz", r.nnz)
        .add("sparsity_percent", r.sparsity_percent).add("solver", r.opt.solver).add("threads", r.threads)
        .add("criterion", r.opt.criterion).add("tol", r.opt.tol)
        .add("status", sphaml::solver::to_string(r.report.status)).add("iterations", r.report.iterations)
        .add("final_measure", r.report.final_measure)
        .add("particles_s", r.particles_s).add("assemble_s", r.assemble_s)
        .add("setup_s", r.report.setup_seconds).add("solve_s", r.report.solve_seconds)
        .add("rel_residual", r.report.relative_residual)
        .add("linf_error", r.error.linf).add("l2_error", r.error.l2).add("sensor_linf_error", r.error.sensor_linf);
    if (r.psi_center) j.add("psi_center", *r.psi_center).add("psi_center_exact", *r.psi_center_exact);
    else j.add_null("psi_center").add_null("psi_center_exact");
    if (!r.report.converged()) j.add("message", r.report.message);
    return j;
}

} // namespace sphaml_tools
