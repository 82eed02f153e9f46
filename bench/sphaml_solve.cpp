// sphaml-solve: solves one scene and prints what happened (one JSON object with --json).

#include <cstdio>
#include <iostream>

#include "cli_common.hpp"

int main(int argc, char** argv)
{
    using namespace sphaml_tools;
    CLI::App app{"sphaml-solve: one SPH Poisson scene of the paper, assembled and solved"};
    case_options opt;
    bool json = false;
    add_case_options(app, opt);
    app.add_flag("--json", json, "print one JSON object on stdout");

    return run_tool("sphaml-solve", app, argc, argv, [&] {
        if (opt.solver == "auto") { // the facade's own defaults, unless given
            const sphaml::solver::poisson_solver_options facade;
            if (app.count("--tol") == 0) opt.tol = facade.tolerance;
            if (app.count("--max-iter") == 0) opt.max_iter = facade.max_iterations;
            opt.criterion = "residual";
        }
        validate_solver_options(opt); // before any work: a bad option costs no assembly
        const case_result r = run_case(opt);
        if (json) {
            std::cout << to_json(r).str() << "\n";
        } else {
            std::printf("%s %dD np=%lld eta=%g kappa=%g: n=%lld nnz=%lld (%.4f%% sparse)\n", opt.case_name.c_str(), opt.dim,
                        static_cast<long long>(opt.np), opt.eta, opt.kappa, static_cast<long long>(r.unknowns),
                        static_cast<long long>(r.nnz), r.sparsity_percent);
            std::printf("%s, %d threads: %s after %d iterations, measure %.3e, |b-Ax|/|b| = %.3e\n",
                        opt.solver.c_str(), r.threads, sphaml::solver::to_string(r.report.status),
                        r.report.iterations, r.report.final_measure, r.report.relative_residual);
            std::printf("time: particles %.3fs, assembly %.3fs, solve %.3fs\n", r.particles_s, r.assemble_s,
                        r.report.solve_seconds);
            std::printf("error: Linf %.6e, L2 %.6e, sensors Linf %.6e\n", r.error.linf, r.error.l2,
                        r.error.sensor_linf);
            if (opt.solver == "auto")
                std::printf("auto ran %s: %s\n", r.report.configuration.c_str(), r.report.configuration_reason.c_str());
            if (!r.report.message.empty()) std::printf("note: %s\n", r.report.message.c_str());
        }
        return r.report.converged() ? 0 : 3;
    });
}
