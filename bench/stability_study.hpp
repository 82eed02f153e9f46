#pragma once
// sphaml-study --stability: where each method stops working. C1 at a few sizes, every run
// solved by AML to a relative residual of 1e-8 (the true residual, so that smoothers and
// operators are compared on one measure), one parameter family at a time around the paper's
// defaults (quintic spline, κ = 1, θ = 0.25, ε = 0.35, V(2,2), serial Gauss–Seidel):
//
//   eta_kappa       disorder η × smoothing length κ × seeds × operator (Brookshaw, lsq2)
//   theta_epsilon   strength threshold θ × interpolation test ε, uniform and disordered
//   kernel          quintic spline, Wendland C2, cubic spline × κ, uniform and disordered
//   smoother_cycle  GS, G-S-S, symmetric GS, damped Jacobi ω ∈ {0.5, 0.8, 1} × V/W/F × ν
//   gss_threads     the racy parallel G-S-S repeated at 1 and 2 threads (AML smoother and
//                   single level): how much its iteration count and its result vary
//   aml_3d          C1-3D on the unit cube (93-point rows): every C/F splitting (RS with and
//                   without its second pass, PMIS, HMIS) × interpolation (standard, direct,
//                   extended+i) × P_max ∈ {0, 4}, AML-CG with V(1,1) hybrid Gauss–Seidel,
//                   uniform and disordered: where classical AMG fills in on wide 3D stencils;
//                   and PMIS / HMIS + extended+i P_max 4 with the finest level coarsened
//                   aggressively (multipass interpolation)
//   conductivity    two materials (k = 1 | k₂ at x = ½, k₂ ∈ {1, 10, 10³, 10⁶}) × operator ×
//                   conductivity treatment (harmonic, arithmetic, interface) × η × solver
//                   (AML V(2,2) with Gauss–Seidel and with damped Jacobi, AML-CG on the
//                   symmetric Brookshaw matrices, AML-GMRES, single-level Gauss–Seidel at the
//                   single-level size): where contrast breaks a solver or a treatment's accuracy
//   neumann         insulated walls, a heated wall and the insulated box (mean zero) × operator
//                   (Brookshaw with mirrored particles, least squares with constrained wall
//                   fits) × η × solver (AML V(2,2), AML-CG on Brookshaw, AML-GMRES)
//   precision       the hierarchy's scalar (double; mixed: a float copy of A and a float
//                   hierarchy; coarse-float: the coarse levels in float) × η × κ × θ × operator,
//                   inside the double AML-CG (Brookshaw) or AML-GMRES (least squares) on the
//                   facade's fast hierarchy: where a float hierarchy stalls the outer method or
//                   costs more than two iterations over double
//
// Every run is one group of /stability/runs in stability.h5; stability.md lists the runs and
// names the regions where a method fails or degrades.

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <new>
#include <sstream>
#include <string>
#include <vector>

#include <sphaml/io/hdf5_file.hpp>

#include "case_runner.hpp"

namespace sphaml_tools {

struct stability_options {
    std::vector<std::int64_t> sizes{128, 512};
    std::vector<std::int64_t> sizes_3d{32}; // Np of the aml_3d sweep ((Np+1)^3 particles)
    std::vector<std::uint64_t> seeds{1, 2, 3};
    std::int64_t single_level_np = 64; // Np of the single-level G-S-S repetitions (slow: O(N^1.5))
    int repetitions = 5;                    // of the G-S-S thread runs
    int max_cycles = 300;                   // a factor ≥ 0.94 does not reach 1e-8 within this
    double eta_disordered = 0.499999;
    std::vector<std::string> sweeps; // the sweeps to run; empty: all
    bool runs(const std::string& sweep) const
    {
        return sweeps.empty() || std::find(sweeps.begin(), sweeps.end(), sweep) != sweeps.end();
    }
};

/// Thresholds of "fails or degrades", from the issue: written into the file beside the runs.
struct degradation_limits {
    double factor = 0.5;
    double operator_complexity = 4.0;
    /// 3D: above this operator complexity aggressive coarsening is called for (the 3D issue).
    double operator_complexity_3d = 2.5;
    /// A float hierarchy that costs more iterations than this over double (the mixed-precision issue).
    int extra_iterations = 2;
};

struct stability_record {
    std::string sweep;
    case_options opt;
    std::string status; // a solve status, or "error" when set-up refused the input
    std::string message;
    int iterations = 0;
    int levels = 0;
    double factor = NAN, grid_complexity = NAN, operator_complexity = NAN;
    double setup_s = NAN, solve_s = NAN, rel_residual = NAN;
    double linf = NAN, l2 = NAN;
    double deviation = NAN; // gss_threads: max |ψ − ψ of the first 1-thread run| / max |ψ|
    int repetition = 0;
    int threads = 1;
    std::string method() const
    {
        if (opt.solver == "gss" || opt.solver == "gs") return "single-level " + opt.solver;
        const std::string outer = opt.solver == "aml-cg" ? "AML-CG " : opt.solver == "aml-gmres" ? "AML-GMRES " : "AML ";
        std::string m = outer + opt.cycle + "(" + std::to_string(opt.nu1) +
                        "," + std::to_string(opt.nu2) + ") " + opt.smoother;
        if (opt.smoother == "jacobi") m += " w=" + to_text(opt.omega);
        if (opt.dim == 3)
            m += ", " + opt.split + (opt.second_pass ? "" : " 1st pass") + " + " + opt.interpolation + " P_max " +
                 std::to_string(opt.p_max) +
                 (opt.aggressive_levels > 0 ? ", aggressive " + std::to_string(opt.aggressive_levels) +
                                                  " (multipass P_max " + std::to_string(opt.aggressive_p_max) + ")"
                                            : "");
        if (has_conductivity(opt.case_name)) m += ", k2=" + to_text(opt.k2) + " " + opt.conductivity;
        if (opt.precision != "double") m += ", " + opt.precision;
        return m;
    }
    static std::string to_text(double v)
    {
        char b[32];
        std::snprintf(b, sizeof b, "%g", v);
        return b;
    }
};

class stability_study {
public:
    stability_study(case_options base, stability_options so, bool quiet)
        : base_(std::move(base)), so_(std::move(so)), quiet_(quiet)
    {
        base_.case_name = "C1";
        base_.solver = "aml";
        base_.smoother = "gs";
        base_.criterion = "residual";
        base_.tol = 1e-8;
        base_.max_iter = so_.max_cycles;
        base_.threads = 1;
    }

    const std::vector<stability_record>& records() const { return records_; }

    void run_all()
    {
        for (const auto np : so_.sizes) {
            if (so_.runs("eta_kappa")) eta_kappa(np);
            if (so_.runs("theta_epsilon")) theta_epsilon(np);
            if (so_.runs("kernel")) kernels(np);
            if (so_.runs("smoother_cycle")) smoother_cycle(np);
            if (so_.runs("gss_threads")) gss_threads(np);
        }
        if (so_.runs("aml_3d"))
            for (const auto np : so_.sizes_3d) aml_3d(np);
        if (so_.runs("conductivity"))
            for (const auto np : so_.sizes) conductivity(np);
        if (so_.runs("neumann"))
            for (const auto np : so_.sizes) neumann(np);
        if (so_.runs("precision"))
            for (const auto np : so_.sizes) precision(np);
    }

    void write(const sphaml::io::group& root) const
    {
        const auto st = root.create_group("stability");
        const degradation_limits lim;
        st.attribute("factor_limit", lim.factor);
        st.attribute("operator_complexity_limit", lim.operator_complexity);
        st.attribute("operator_complexity_limit_3d", lim.operator_complexity_3d);
        st.attribute("tolerance", base_.tol);
        st.attribute("max_cycles", so_.max_cycles);
        const auto runs = st.create_group("runs");
        char name[32];
        for (std::size_t k = 0; k < records_.size(); ++k) {
            const auto& r = records_[k];
            std::snprintf(name, sizeof name, "%05zu", k);
            const auto g = runs.create_group(name);
            g.attribute("sweep", r.sweep);
            g.attribute("method", r.method());
            g.attribute("dim", r.opt.dim);
            g.attribute("split", r.opt.split);
            g.attribute("second_pass", r.opt.second_pass);
            g.attribute("interpolation", r.opt.interpolation);
            g.attribute("p_max", r.opt.p_max);
            g.attribute("aggressive_levels", r.opt.aggressive_levels);
            g.attribute("np", r.opt.np);
            g.attribute("eta", r.opt.eta);
            g.attribute("seed", static_cast<std::int64_t>(r.opt.seed));
            g.attribute("kappa", r.opt.kappa);
            g.attribute("kernel", r.opt.kernel);
            g.attribute("operator", r.opt.laplacian);
            g.attribute("solver", r.opt.solver);
            g.attribute("theta", r.opt.theta);
            g.attribute("epsilon", r.opt.epsilon);
            g.attribute("cycle", r.opt.cycle);
            g.attribute("nu", r.opt.nu1);
            g.attribute("smoother", r.opt.smoother);
            g.attribute("omega", r.opt.omega);
            g.attribute("threads", r.threads);
            g.attribute("repetition", r.repetition);
            g.attribute("status", r.status);
            g.attribute("message", r.message);
            g.attribute("iterations", r.iterations);
            g.attribute("levels", r.levels);
            g.attribute("convergence_factor", r.factor);
            g.attribute("grid_complexity", r.grid_complexity);
            g.attribute("operator_complexity", r.operator_complexity);
            g.attribute("setup_s", r.setup_s);
            g.attribute("solve_s", r.solve_s);
            g.attribute("rel_residual", r.rel_residual);
            g.attribute("linf_error", r.linf);
            g.attribute("l2_error", r.l2);
            g.attribute("deviation", r.deviation);
            g.attribute("case", r.opt.case_name);
            g.attribute("k2", has_conductivity(r.opt.case_name) ? r.opt.k2 : 1.0);
            g.attribute("conductivity", has_conductivity(r.opt.case_name) ? r.opt.conductivity : std::string("none"));
            g.attribute("precision", r.opt.precision);
        }
    }

    /// The summary: every flagged run with the reason, then the tables of each sweep.
    std::string markdown() const
    {
        const degradation_limits lim;
        std::ostringstream md;
        md << "# sphaml stability study\n\nC1 on the unit square; AML to relative residual " << base_.tol
           << " (at most " << so_.max_cycles << " cycles); defaults quintic spline, kappa = 1, theta = 0.25, "
              "epsilon = 0.35, V(2,2), serial GS. One family of parameters varies at a time.\n\n"
              "A run is flagged when its status is not converged, its convergence factor is >= "
           << lim.factor << ", its operator complexity is >= " << lim.operator_complexity << " (>= "
           << lim.operator_complexity_3d << " in the 3D sweep aml_3d, C1-3D with AML-CG)"
           << ", (sweep precision) it takes more than " << lim.extra_iterations
           << " iterations over the same run in double, or (across sizes) its error does not decrease with Np.\n\n";

        md << "## Flagged runs\n\n| sweep | Np | eta | seed | kappa | kernel | operator | theta | epsilon | method | "
              "threads | why |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        int flagged = 0;
        for (const auto& r : records_) {
            std::vector<std::string> why;
            if (r.status != "converged") why.push_back(r.status + (r.message.empty() ? "" : ": " + r.message));
            if (r.factor >= lim.factor) why.push_back("factor " + fmt3(r.factor));
            if (r.operator_complexity >= (r.opt.dim == 3 ? lim.operator_complexity_3d : lim.operator_complexity))
                why.push_back("operator complexity " + fmt3(r.operator_complexity));
            if (const auto* d = double_twin(r); d && r.status == "converged" &&
                                                r.iterations > d->iterations + lim.extra_iterations)
                why.push_back(std::to_string(r.iterations) + " iterations, " + std::to_string(d->iterations) +
                              " in double");
            if (why.empty()) continue;
            ++flagged;
            md << row_prefix(r) << " | " << join(why, "; ") << " |\n";
        }
        for (const auto& [key, pair] : error_pairs()) {
            const auto& [small, large] = pair;
            if (!(large->linf < small->linf)) {
                ++flagged;
                md << row_prefix(*large) << " | Linf error " << fmt3(large->linf) << " at Np = " << large->opt.np
                   << " is not below " << fmt3(small->linf) << " at Np = " << small->opt.np << " |\n";
            }
        }
        md << "\n" << flagged << " flagged of " << records_.size() << " runs.\n";

        md << "\n## Observed order of the L-inf error between sizes (eta_kappa, kernel, conductivity and neumann sweeps)\n\n"
              "| sweep | eta | seed | kappa | kernel | operator | Np | Linf | Np | Linf | order |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& [key, pair] : error_pairs()) {
            const auto& [s, l] = pair;
            md << "| " << order_label(*l) << " | " << l->opt.eta << " | " << l->opt.seed << " | " << l->opt.kappa << " | "
               << l->opt.kernel << " | " << l->opt.laplacian << " | " << s->opt.np << " | " << fmt3(s->linf) << " | "
               << l->opt.np << " | " << fmt3(l->linf) << " | "
               << fmt3(std::log(s->linf / l->linf) / std::log(static_cast<double>(l->opt.np) / s->opt.np)) << " |\n";
        }

        md << "\n## All runs\n\n| sweep | Np | eta | seed | kappa | kernel | operator | theta | epsilon | method | "
              "threads | status | cycles | factor | grid cx | op cx | setup s | solve s | Linf | deviation |\n"
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        for (const auto& r : records_)
            md << row_prefix(r) << " | " << r.status << " | " << r.iterations << " | " << fmt3(r.factor) << " | "
               << fmt3(r.grid_complexity) << " | " << fmt3(r.operator_complexity) << " | " << fmt3(r.setup_s)
               << " | " << fmt3(r.solve_s) << " | " << fmt3(r.linf) << " | " << fmt3(r.deviation) << " |\n";
        return md.str();
    }

private:
    void progress(const std::string& what) const
    {
        if (!quiet_) std::fprintf(stderr, "[stability %7.1fs] %s\n", clock_.seconds(), what.c_str());
    }

    /// Solves `ps` with `o` and records it; a set-up that refuses the input, or runs out of
    /// memory, is recorded as "error".
    template <int Dim>
    stability_record& solve(const std::string& sweep, const basic_prepared_scene<Dim>& ps, const case_options& o)
    {
        stability_record r;
        r.sweep = sweep;
        r.opt = o;
        try {
            const case_result res = solve_scene(ps, o);
            r.status = sphaml::solver::to_string(res.report.status);
            r.message = res.report.message;
            r.iterations = res.report.iterations;
            r.factor = res.report.convergence_factor;
            r.setup_s = res.report.setup_seconds;
            r.solve_s = res.report.solve_seconds;
            r.rel_residual = res.report.relative_residual;
            r.linf = res.error.linf;
            r.l2 = res.error.l2;
            r.threads = res.threads;
            if (res.setup) {
                r.levels = static_cast<int>(res.setup->levels.size());
                r.grid_complexity = res.setup->grid_complexity;
                r.operator_complexity = res.setup->operator_complexity;
            }
            last_psi_ = res.psi;
        } catch (const sphaml::error& e) {
            r.status = "error";
            r.message = e.what();
            last_psi_.clear();
        } catch (const std::bad_alloc&) {
            r.status = "error";
            r.message = "out of memory";
            last_psi_.clear();
        }
        records_.push_back(std::move(r));
        return records_.back();
    }

    case_options scene_options(std::int64_t np, double eta, std::uint64_t seed = 1) const
    {
        case_options o = base_;
        o.np = np;
        o.eta = eta;
        o.seed = seed;
        return o;
    }

    std::vector<double> etas() const { return {0.0, 0.1, 0.25, 0.4, 0.49, so_.eta_disordered}; }
    std::vector<std::uint64_t> seeds_for(double eta) const
    {
        return eta == 0.0 ? std::vector<std::uint64_t>{so_.seeds.front()} : so_.seeds;
    }

    void eta_kappa(std::int64_t np)
    {
        for (const std::string op : {"brookshaw", "lsq2"})
            for (const double kappa : {1.0, 1.2, 1.5, 2.0}) {
                progress("Np=" + std::to_string(np) + " eta x kappa, " + op + ", kappa=" + stability_record::to_text(kappa));
                for (const double eta : etas())
                    for (const auto seed : seeds_for(eta)) {
                        case_options o = scene_options(np, eta, seed);
                        o.kappa = kappa;
                        o.laplacian = op;
                        const prepared_scene ps = prepare_scene(o);
                        solve("eta_kappa", ps, o);
                    }
            }
    }

    void theta_epsilon(std::int64_t np)
    {
        for (const double eta : {0.0, so_.eta_disordered}) {
            progress("Np=" + std::to_string(np) + " theta x epsilon, eta=" + stability_record::to_text(eta));
            const case_options o0 = scene_options(np, eta);
            const prepared_scene ps = prepare_scene(o0);
            for (const double theta : {0.05, 0.1, 0.25, 0.5, 0.75, 0.9})
                for (const double epsilon : {0.0, 0.1, 0.2, 0.35, 0.5, 0.8}) {
                    case_options o = o0;
                    o.theta = theta;
                    o.epsilon = epsilon;
                    solve("theta_epsilon", ps, o);
                }
        }
    }

    void kernels(std::int64_t np)
    {
        progress("Np=" + std::to_string(np) + " kernels");
        for (const std::string kernel : {"quintic", "wendland", "cubic"})
            for (const double eta : {0.0, so_.eta_disordered})
                for (const double kappa : {1.0, 1.5, 2.0}) {
                    case_options o = scene_options(np, eta);
                    o.kernel = kernel;
                    o.kappa = kappa;
                    const prepared_scene ps = prepare_scene(o);
                    solve("kernel", ps, o);
                }
    }

    void smoother_cycle(std::int64_t np)
    {
        struct smoother_choice {
            std::string name;
            double omega;
        };
        const std::vector<smoother_choice> smoothers = {{"gs", 0.8},     {"gss", 0.8},     {"sgs", 0.8},
                                                        {"jacobi", 0.5}, {"jacobi", 0.8}, {"jacobi", 1.0}};
        for (const double eta : {0.0, so_.eta_disordered}) {
            progress("Np=" + std::to_string(np) + " smoother x cycle, eta=" + stability_record::to_text(eta));
            const case_options o0 = scene_options(np, eta);
            const prepared_scene ps = prepare_scene(o0);
            for (const auto& sm : smoothers)
                for (const std::string cycle : {"V", "W", "F"})
                    for (const int nu : {1, 2}) {
                        case_options o = o0;
                        o.smoother = sm.name;
                        o.omega = sm.omega;
                        o.cycle = cycle;
                        o.nu1 = o.nu2 = nu;
                        o.threads = sm.name == "gss" ? omp_get_num_procs() : 1;
                        solve("smoother_cycle", ps, o);
                    }
        }
    }

    /// The racy G-S-S: its sweeps read neighbours that another thread may or may not have
    /// updated yet, so its result may change from run to run at 2 threads (Algorithm 2).
    void gss_threads(std::int64_t aml_np)
    {
        for (const double eta : {0.0, so_.eta_disordered})
            for (const std::string solver : {"aml", "gss"}) {
                // The single-level runs once, at their own size, with the first AML size.
                if (solver == "gss" && aml_np != so_.sizes.front()) continue;
                const std::int64_t np = solver == "gss" ? so_.single_level_np : aml_np;
                progress("Np=" + std::to_string(np) + " G-S-S repetitions (" + solver +
                         "), eta=" + stability_record::to_text(eta));
                const case_options o0 = scene_options(np, eta);
                const prepared_scene ps = prepare_scene(o0);
                std::vector<double> reference;
                for (int threads = 1; threads <= std::max(2, omp_get_num_procs()); ++threads)
                    for (int rep = 0; rep < so_.repetitions; ++rep) {
                        case_options o = o0;
                        o.solver = solver;
                        o.smoother = "gss";
                        o.threads = threads;
                        if (solver == "gss") o.max_iter = 1000000;
                        auto& r = solve("gss_threads", ps, o);
                        r.repetition = rep;
                        r.threads = threads;
                        if (last_psi_.empty()) continue;
                        if (reference.empty()) reference = last_psi_;
                        double d = 0.0, scale = 0.0;
                        for (std::size_t i = 0; i < reference.size(); ++i) {
                            d = std::max(d, std::abs(last_psi_[i] - reference[i]));
                            scale = std::max(scale, std::abs(reference[i]));
                        }
                        r.deviation = scale > 0.0 ? d / scale : d;
                    }
            }
    }

    /// Classical AMG on the 93-point rows of C1-3D: every splitting × interpolation × P_max.
    void aml_3d(std::int64_t np)
    {
        struct split_choice {
            std::string split;
            bool second_pass;
        };
        const std::vector<split_choice> splits = {{"rs", true}, {"rs", false}, {"pmis", true}, {"hmis", true}};
        for (const double eta : {0.0, so_.eta_disordered}) {
            progress("Np=" + std::to_string(np) + " 3D splitting x interpolation, eta=" + stability_record::to_text(eta));
            case_options o0 = scene_options(np, eta);
            o0.dim = 3;
            const auto ps = prepare_scene<3>(o0);
            for (const auto& sp : splits)
                for (const std::string interpolation : {"standard", "direct", "extended-i"})
                    for (const int p_max : {0, 4}) {
                        case_options o = o0;
                        o.solver = "aml-cg";
                        o.smoother = "hybrid-gs";
                        o.nu1 = o.nu2 = 1;
                        o.backward_post = true;
                        o.split = sp.split;
                        o.second_pass = sp.second_pass;
                        o.interpolation = interpolation;
                        o.p_max = p_max;
                        o.threads = omp_get_num_procs();
                        solve("aml_3d", ps, o);
                        if (sp.split != "rs" && interpolation == "extended-i" && p_max == 4) {
                            o.aggressive_levels = 1;
                            solve("aml_3d", ps, o);
                        }
                    }
        }
    }

    /// Two materials with contrast k₂: every treatment and solver, uniform and disordered.
    void conductivity(std::int64_t np)
    {
        struct solver_choice {
            std::string solver, smoother;
            double omega;
        };
        const std::vector<solver_choice> solvers = {
            {"aml", "gs", 0.8}, {"aml", "jacobi", 0.8}, {"aml-cg", "sgs", 0.8}, {"aml-gmres", "gs", 0.8}, {"gs", "gs", 0.8}};
        for (const double k2 : {1.0, 10.0, 1e3, 1e6})
            for (const std::string op : {"brookshaw", "lsq2"})
                for (const std::string treatment : {"harmonic", "arithmetic", "interface"}) {
                    progress("Np=" + std::to_string(np) + " conductivity, k2=" + stability_record::to_text(k2) + ", " +
                             op + " " + treatment);
                    for (const double eta : {0.0, so_.eta_disordered}) {
                        case_options o0 = scene_options(np, eta);
                        o0.case_name = "two-materials";
                        o0.k2 = k2;
                        o0.laplacian = op;
                        o0.conductivity = treatment;
                        const prepared_scene ps = prepare_scene(o0);
                        for (const auto& sc : solvers) {
                            if (sc.solver == "aml-cg" && op != "brookshaw") continue; // CG needs symmetry
                            // single level once, at its own (small) size: O(N^1.5) sweeps
                            if (sc.solver == "gs" && np != so_.sizes.front()) continue;
                            case_options o = o0;
                            o.solver = sc.solver;
                            o.smoother = sc.smoother;
                            o.omega = sc.omega;
                            if (sc.solver == "gs") {
                                // 20 000 sweeps: a few times what Np 64 needs at k2 = 1, so a
                                // contrast that stalls Gauss–Seidel shows as the iteration limit
                                o.np = so_.single_level_np;
                                o.max_iter = 20000;
                                solve("conductivity", prepare_scene(o), o);
                            } else {
                                solve("conductivity", ps, o);
                            }
                        }
                    }
                }
    }

    /// The Neumann scenes (insulated and heated walls, the insulated box solved up to its
    /// mean): both operators, uniform and disordered, AML V(2,2), AML-CG (Brookshaw) and
    /// AML-GMRES.
    void neumann(std::int64_t np)
    {
        for (const std::string scene : {"insulated", "heated-wall", "insulated-box"})
            for (const std::string op : {"brookshaw", "lsq2"}) {
                progress("Np=" + std::to_string(np) + " neumann, " + scene + ", " + op);
                for (const double eta : {0.0, so_.eta_disordered}) {
                    case_options o0 = scene_options(np, eta);
                    o0.case_name = scene;
                    o0.laplacian = op;
                    const prepared_scene ps = prepare_scene(o0);
                    for (const std::string solver : {"aml", "aml-cg", "aml-gmres"}) {
                        if (solver == "aml-cg" && op != "brookshaw") continue; // CG needs symmetry
                        case_options o = o0;
                        o.solver = solver;
                        o.smoother = solver == "aml-cg" ? "sgs" : "gs";
                        solve("neumann", ps, o);
                    }
                }
            }
    }

    /// The precision sweep: the scalar of the hierarchy against double, the Krylov method in
    /// double around it, on the facade's fast hierarchy (HMIS + extended+i P_max 4, V(1,1)
    /// hybrid Gauss–Seidel with a backward post-sweep).
    void precision(std::int64_t np)
    {
        for (const std::string op : {"brookshaw", "lsq2"})
            for (const double kappa : {1.0, 1.5}) {
                progress("Np=" + std::to_string(np) + " precision, " + op + ", kappa=" + stability_record::to_text(kappa));
                for (const double eta : {0.0, so_.eta_disordered}) {
                    case_options o0 = scene_options(np, eta);
                    o0.kappa = kappa;
                    o0.laplacian = op;
                    o0.solver = op == "brookshaw" ? "aml-cg" : "aml-gmres";
                    o0.split = "hmis";
                    o0.interpolation = "extended-i";
                    o0.p_max = 4;
                    o0.nu1 = o0.nu2 = 1;
                    o0.smoother = "hybrid-gs";
                    o0.backward_post = true;
                    const prepared_scene ps = prepare_scene(o0);
                    for (const double theta : {0.25, 0.5})
                        for (const std::string p : {"double", "mixed", "coarse-float"}) {
                            case_options o = o0;
                            o.theta = theta;
                            o.precision = p;
                            solve("precision", ps, o);
                        }
                }
            }
    }

    /// The double run of a precision-sweep run in another precision (the same size, scene and
    /// θ, recorded before it), or null.
    const stability_record* double_twin(const stability_record& r) const
    {
        if (r.sweep != "precision" || r.opt.precision == "double") return nullptr;
        for (const auto& d : records_)
            if (d.sweep == "precision" && d.opt.precision == "double" && d.opt.np == r.opt.np && d.opt.eta == r.opt.eta &&
                d.opt.kappa == r.opt.kappa && d.opt.theta == r.opt.theta && d.opt.laplacian == r.opt.laplacian)
                return &d;
        return nullptr;
    }

    /// The same scene and solver at the smallest and the largest size, for the error's order.
    std::map<std::string, std::pair<const stability_record*, const stability_record*>> error_pairs() const
    {
        std::map<std::string, std::pair<const stability_record*, const stability_record*>> pairs;
        if (so_.sizes.size() < 2) return pairs;
        const auto small_np = so_.sizes.front(), large_np = so_.sizes.back();
        auto key = [](const stability_record& r) {
            std::ostringstream k;
            k << order_label(r) << "|" << r.opt.eta << "|" << r.opt.seed << "|" << r.opt.kappa << "|" << r.opt.kernel
              << "|" << r.opt.laplacian;
            return k.str();
        };
        // The heat sweeps' order from their Krylov runs (one solver each, as the others reach
        // the same ψ to the tolerance).
        auto counts = [](const stability_record& r) {
            if (r.sweep == "eta_kappa" || r.sweep == "kernel") return true;
            return (r.sweep == "conductivity" || r.sweep == "neumann") && r.opt.solver == "aml-gmres";
        };
        std::map<std::string, const stability_record*> small;
        for (const auto& r : records_)
            if (counts(r) && r.status == "converged" && r.opt.np == small_np) small[key(r)] = &r;
        for (const auto& r : records_)
            if (counts(r) && r.status == "converged" && r.opt.np == large_np) {
                const auto it = small.find(key(r));
                if (it != small.end()) pairs[key(r)] = {it->second, &r};
            }
        return pairs;
    }

    /// The sweep, and for the heat sweeps the scene (and contrast and treatment).
    static std::string order_label(const stability_record& r)
    {
        if (r.sweep == "neumann") return r.sweep + " " + r.opt.case_name;
        if (r.sweep == "conductivity")
            return r.sweep + " k2=" + stability_record::to_text(r.opt.k2) + " " + r.opt.conductivity;
        return r.sweep;
    }

    static std::string fmt3(double v)
    {
        if (std::isnan(v)) return "-";
        char b[32];
        std::snprintf(b, sizeof b, "%.3g", v);
        return b;
    }

    static std::string join(const std::vector<std::string>& parts, const std::string& sep)
    {
        std::string s;
        for (std::size_t k = 0; k < parts.size(); ++k) s += (k ? sep : "") + parts[k];
        return s;
    }

    static std::string row_prefix(const stability_record& r)
    {
        std::ostringstream s;
        s << "| " << r.sweep << " | " << r.opt.np << " | " << r.opt.eta << " | " << r.opt.seed << " | " << r.opt.kappa
          << " | " << r.opt.kernel << " | " << r.opt.laplacian << " | " << r.opt.theta << " | " << r.opt.epsilon
          << " | " << r.method() << " | " << r.threads;
        return s.str();
    }

    case_options base_;
    stability_options so_;
    bool quiet_;
    sphaml::stopwatch clock_;
    std::vector<stability_record> records_;
    std::vector<double> last_psi_;
};

} // namespace sphaml_tools
