#pragma once
// Command-line plumbing shared by sphaml-solve and sphaml-study: the case options and the
// rule that every failure is one line on stderr and a non-zero exit (2: bad input).

#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include <sphaml/io/atomic_file.hpp>

#include "allocator_policy.hpp"
#include "case_runner.hpp"

namespace sphaml_tools {

/// The HDF5 group of a scene, as sphaml-study and sphaml-solve-mpi --h5 write it:
/// C1_eta0.499999_np64, C2-3D_eta0_np16.
inline std::string scene_group_name(const case_options& o)
{
    char eta[32];
    std::snprintf(eta, sizeof eta, "%g", o.eta);
    return o.case_name + (o.dim == 3 ? "-3D" : "") + "_eta" + (o.eta == 0.0 ? "0" : eta) + "_np" + std::to_string(o.np);
}

/// The scene and its particles: --case, --dim, --np, --eta (sphaml-solve and sphaml-solve-mpi).
inline void add_scene_options(CLI::App& app, case_options& opt)
{
    app.add_option("--case", opt.case_name,
                   "scene: C1 (polynomial, Eq. 2), C2 (trigonometric, Eq. 3), smooth-k (k = 1 + sin sin / 2), "
                   "two-materials (k = 1 | k2 at x = 1/2), insulated (dPsi/dn = 0 at x = 0, 1), heated-wall (a flux "
                   "through x = 0, 1) or insulated-box (every wall insulated, solved up to the mean)")
        ->check(CLI::IsMember({"C1", "C2", "smooth-k", "two-materials", "insulated", "heated-wall", "insulated-box"}));
    app.add_option("--k2", opt.k2, "two-materials: conductivity of the right half, > 0 (default 1000)");
    app.add_option("--conductivity", opt.conductivity,
                   "smooth-k, two-materials: harmonic (mean, default), arithmetic (mean), interface (series "
                   "conductivity across the located interface), fit (lsq2 only: k lap + grad k . grad) or "
                   "interface-fit (lsq2, two-materials: the fit across the interface with its jump conditions, "
                   "second order)")
        ->check(CLI::IsMember({"harmonic", "arithmetic", "interface", "fit", "interface-fit"}));
    app.add_option("--dim", opt.dim, "dimension: 2 (the unit square, default) or 3 (the unit cube)")
        ->check(CLI::IsMember({2, 3}));
    app.add_option("--np", opt.np, "particle spacings per side: (np+1)^dim particles, dx = 1/np");
    app.add_option("--eta", opt.eta, "canonical disorder R = eta*dx, 0 <= eta < 0.5 (paper: 0.499999)");
}

/// Options that describe one scene and its solve.
inline void add_case_options(CLI::App& app, case_options& opt, bool single_values = true)
{
    if (single_values) {
        add_scene_options(app, opt);
        app.add_option("--solver", opt.solver,
                       "auto (default: sphaml::poisson_solver picks the configuration from the matrix), "
                       "gs (serial Gauss-Seidel), gss (parallel Gauss-Seidel-Silva), aml (stand-alone AML cycles) "
                       "aml-cg (AML-preconditioned conjugate gradients, symmetric matrices), aml-gmres or "
                       "aml-bicgstab (AML-preconditioned, any matrix)")
            ->check(CLI::IsMember({"auto", "gs", "gss", "aml", "aml-cg", "aml-gmres", "aml-bicgstab"}));
        app.add_option("--precision", opt.precision,
                       "double (default); mixed (a float copy of A and a float hierarchy inside the double Krylov "
                       "method) or coarse-float (the finest level on the double A, every coarser level in float): "
                       "with auto, or aml-cg, aml-gmres, aml-bicgstab and a hybrid GS smoother")
            ->check(CLI::IsMember({"double", "mixed", "coarse-float"}));
    }
    app.add_option("--kappa", opt.kappa, "smoothing length h = kappa*dx (default 1)");
    app.add_option("--operator", opt.laplacian,
                   "Laplacian: brookshaw (Eq. 11, the paper's) or lsq2 (second-order least squares, exact for "
                   "quadratics on any layout)")
        ->check(CLI::IsMember({"brookshaw", "lsq2"}));
    app.add_option("--seed", opt.seed, "seed of the canonical disorder (>= 0)")->check(CLI::NonNegativeNumber);
    app.add_option("--kernel", opt.kernel, "quintic (default), wendland or cubic")
        ->check(CLI::IsMember({"quintic", "wendland", "cubic"}));
    app.add_option("--threads", opt.threads, "OpenMP threads (default: all)")->check(CLI::Range(0, 4096));
    app.add_option("--tol", opt.tol, "tolerance of the stopping rule (default 1e-8; auto: 1e-12 on |b-Ax|/|b|, or a backward error <= 1e-15)");
    app.add_option("--max-iter", opt.max_iter, "iteration limit (default 1000000; auto: 1000)");
    app.add_option("--criterion", opt.criterion,
                   "stopping rule: update (Eq. 21, default), residual-change (Eq. 22) or residual (|b-Ax|/|b|)")
        ->check(CLI::IsMember({"update", "residual-change", "residual"}));
    app.add_option("--theta", opt.theta, "AML strength threshold theta, 0 < theta < 1 (default 0.25)");
    app.add_option("--epsilon", opt.epsilon, "AML interpolation test epsilon of Eq. 28, >= 0 (default 0.35)");
    app.add_option("--cycle", opt.cycle,
                   "AML cycle V, W, F or K (Krylov cycle: two flexible-CG steps per coarse level; --solver aml "
                   "or aml-gmres only) (default V)")
        ->check(CLI::IsMember({"V", "W", "F", "K"}));
    app.add_option("--nu1", opt.nu1, "AML pre-smoothing sweeps (default 2)");
    app.add_option("--nu2", opt.nu2, "AML post-smoothing sweeps (default 2)");
    app.add_option("--smoother", opt.smoother,
                   "AML smoother: " + smoother_names + ", or auto (sgs for aml-cg, gs otherwise)")
        ->check(CLI::IsMember({"auto", "gs", "gss", "sgs", "jacobi", "l1-jacobi", "chebyshev", "mc-gs", "mc-sgs",
                               "hybrid-gs", "hybrid-sgs"}));
    app.add_option("--omega", opt.omega, "damped Jacobi weight omega, 0 < omega <= 2 (default 0.8)");
    app.add_option("--max-levels", opt.max_levels, "AML levels including the finest (default 30)");
    app.add_option("--interpolation", opt.interpolation, "AML interpolation: standard (Eq. 27), direct or extended-i")
        ->check(CLI::IsMember({"standard", "direct", "extended-i"}));
    app.add_option("--split", opt.split, "AML C/F splitting: rs (Ruge-Stueben, default), pmis or hmis")
        ->check(CLI::IsMember({"rs", "pmis", "hmis"}));
    app.add_flag("!--no-second-pass", opt.second_pass, "AML: first-pass Ruge-Stueben splitting only");
    app.add_option("--rs-ties", opt.rs_ties,
                   "AML: which undecided point of largest measure the Ruge-Stueben first pass takes: lowest-index "
                   "(default; a lattice coarsens regularly) or last-changed (hypre's and AMGCL's lists)")
        ->check(CLI::IsMember({"lowest-index", "last-changed"}));
    app.add_option("--p-max", opt.p_max,
                   "AML: at most this many interpolation weights per row, the largest kept and the row sum "
                   "restored (hypre's PMaxElmts; default 0: no limit)");
    app.add_option("--aggressive-levels", opt.aggressive_levels,
                   "AML: the first this many levels are coarsened aggressively, the split's C points split again on "
                   "distance-two couplings, with multipass interpolation (hypre's agg_num_levels; default 0: off)");
    app.add_option("--aggressive-p-max", opt.aggressive_p_max,
                   "AML: at most this many multipass weights per row on the aggressive levels (default 4; 0: no "
                   "limit)");
    app.add_flag("--backward-post", opt.backward_post,
                 "AML: post-smoothing sweeps run backward (gs, mc-gs, hybrid-gs): with gs, V(nu,nu) is symmetric "
                 "for aml-cg at half the cost of sgs");
}

/// --malloc keep|default (allocator_policy.hpp), applied by the caller after parsing.
inline void add_malloc_option(CLI::App& app, std::string& mode)
{
    app.add_option("--malloc", mode,
                   "keep (default): glibc keeps freed memory for reuse instead of unmapping it, which saves the "
                   "page faults of re-touching it (for everything in the process); default: glibc as it is")
        ->check(CLI::IsMember({"keep", "default"}));
}

/// Parses, runs `body` and maps every failure to one stderr line and an exit code:
/// 2 for bad options or parameters, 1 for anything else.
/// Writes `text` to path + ".tmp" and renames it: a killed run leaves no truncated file.
inline void write_atomically(const std::string& path, const std::string& text)
{
    sphaml::io::write_file_atomically(path, text, "sphaml");
}

inline int run_tool(const std::string& tool, CLI::App& app, int argc, char** argv, const std::function<int()>& body)
{
    std::string malloc = "keep";
    add_malloc_option(app, malloc);
    try {
        app.parse(argc, argv);
        apply_malloc_mode(malloc);
    } catch (const CLI::CallForHelp&) {
        std::cout << app.help();
        return 0;
    } catch (const CLI::ParseError& e) {
        std::cerr << tool << ": error: " << e.what() << " (see --help)\n";
        return 2;
    }
    try {
        return body();
    } catch (const sphaml::invalid_parameter& e) {
        std::cerr << tool << ": error: " << e.what() << "\n";
        return 2;
    } catch (const std::exception& e) {
        std::cerr << tool << ": error: " << e.what() << "\n";
        return 1;
    }
}

} // namespace sphaml_tools
