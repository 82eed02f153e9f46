// sphaml-solve: solves one scene, or the layout of a particle file (--particles), and prints
// what happened (one JSON object with --json).

#include <omp.h>

#include <cstdio>
#include <iostream>

#include "cli_common.hpp"
#include "particle_file_run.hpp"

namespace sphaml_tools {
/// The --particles options.
inline void add_particle_file_options(CLI::App& app, particle_file_options& o)
{
    app.add_option("--particles", o.path,
                   "solve the layout of a particle file (CSV, legacy VTK, VTK XML .vtu / .vtp, PySPH HDF5 .h5, "
                   "H5Part) instead of a scene of the paper; its arrays name the walls, values and fields "
                   "(--dirichlet-array, ...)");
    app.add_option("--format", o.format,
                   "the particle file's format: auto (from the extension), csv, vtk, vtu, vtp, pysph, h5part")
        ->check(CLI::IsMember({"auto", "csv", "vtk", "vtu", "vtp", "pysph", "h5part"}));
    app.add_option("--pysph-type", o.pysph_type, "the PySPH particle type to read (default: the file's only one)");
    app.add_option("--out", o.out, "write the file's arrays with psi (and error) in the input's format");
    app.add_option("--h5", o.h5, "write the solution as the study's HDF5 with an XDMF sidecar (ParaView)");
    app.add_option("--spacing", o.spacing, "the layout's mean spacing (default: from the volume array)");
    app.add_option("--dirichlet-array", o.names.dirichlet, "flag array of the wall particles (default dirichlet)");
    app.add_option("--neumann-array", o.names.neumann, "flag array of the Neumann wall particles (default neumann)");
    app.add_option("--value-array", o.names.value, "Dirichlet values (default value; absent: 0)");
    app.add_option("--source-array", o.names.source, "source f (default source; absent: 0)");
    app.add_option("--flux-array", o.names.flux, "Neumann data dPsi/dn (default flux)");
    app.add_option("--normal-array", o.names.normal, "outward normals NAME_x, NAME_y[, NAME_z] (default normal)");
    app.add_option("--k-array", o.names.conductivity, "conductivity (default k; absent: none)");
    app.add_option("--volume-array", o.names.volume, "particle volumes (default volume; absent: dx^d)");
    app.add_option("--h-array", o.names.smoothing_length, "smoothing lengths (default h; absent: kappa dx)");
    app.add_option("--exact-array", o.names.exact, "the exact solution, for the error (default exact)");
}

} // namespace sphaml_tools

int main(int argc, char** argv)
{
    using namespace sphaml_tools;
    CLI::App app{"sphaml-solve: one SPH Poisson scene of the paper, assembled and solved"};
    case_options opt;
    bool json = false;
    add_case_options(app, opt);
    app.add_flag("--json", json, "print one JSON object on stdout");
    particle_file_options file;
    add_particle_file_options(app, file);

    return run_tool("sphaml-solve", app, argc, argv, [&] {
        if (!file.path.empty()) { // a user's layout: the scene options that apply to it
            file.dim = app.count("--dim") ? opt.dim : 0;
            file.laplacian = app.count("--operator") ? opt.laplacian : "lsq2";
            file.tol = app.count("--tol") ? opt.tol : 0.0;
            file.json = json;
            if (opt.threads > 0) omp_set_num_threads(opt.threads);
            return run_particle_file(file);
        }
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
