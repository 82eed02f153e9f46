// sphaml-study: the main job. Solves C1 and C2 on uniform and disordered particles over a
// range of resolutions with every solver and writes a Markdown summary table.

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>
#include <filesystem>

#include "cli_common.hpp"

int main(int argc, char** argv)
{
    using namespace sphaml_tools;
    CLI::App app{"sphaml-study: the paper's cases over a range of resolutions"};
    case_options base;
    std::string out_dir = "results";
    std::int64_t min_np = 8, max_np = 256, max_np_single = 64;
    double eta_disordered = 0.499999;
    bool quiet = false;
    add_case_options(app, base, false);
    app.add_option("--out", out_dir, "directory for summary.md (created if missing)");
    app.add_option("--min-np", min_np, "smallest Np (default 8)");
    app.add_option("--max-np", max_np, "largest Np for the AML solvers; Np doubles from --min-np (default 256)");
    app.add_option("--max-np-single", max_np_single,
                   "largest Np for the single-level solvers gs and gss, whose time grows like N^2 (default 64)");
    app.add_option("--eta", eta_disordered, "disorder of the non-uniform runs (default 0.499999)");
    app.add_flag("--quiet", quiet, "no progress lines on stderr");

    return run_tool("sphaml-study", app, argc, argv, [&] {
        if (min_np < 2 || max_np < min_np)
            throw sphaml::invalid_parameter("--min-np = " + std::to_string(min_np) + ", --max-np = " +
                                            std::to_string(max_np) + ", expected 2 <= min-np <= max-np");
        std::ostringstream md;
        md << "| case | eta | Np | n | nnz | solver | threads | status | iterations | solve s | Linf error | L2 error |"
              " order Linf |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        std::printf("%-4s %-9s %5s %8s %9s %-4s %3s %-14s %8s %10s %12s %12s %6s\n", "case", "eta", "Np", "n", "nnz",
                    "slv", "thr", "status", "iters", "solve_s", "Linf", "L2", "order");
        for (const std::string c : {"C1", "C2"})
            for (const double eta : {0.0, eta_disordered})
                for (const std::string s : {"gs", "gss", "aml", "aml-cg"}) {
                    double prev_linf = 0.0;
                    const bool single = s == "gs" || s == "gss";
                    for (std::int64_t np = min_np; np <= (single ? max_np_single : max_np); np *= 2) {
                        case_options o = base;
                        o.case_name = c;
                        o.eta = eta;
                        o.np = np;
                        o.solver = s;
                        if (!quiet) std::fprintf(stderr, "[study] %s eta=%g Np=%lld %s ...\n", c.c_str(), eta,
                                                 static_cast<long long>(np), s.c_str());
                        if (!single) o.criterion = "residual"; // AML and CG: ||b - Ax|| / ||b|| < tol
                        const case_result r = run_case(o);
                        const double order = prev_linf > 0.0 ? std::log2(prev_linf / r.error.linf) : 0.0;
                        char line[512];
                        std::snprintf(line, sizeof line, "%-4s %-9g %5lld %8lld %9lld %-4s %3d %-14s %8d %10.4f %12.4e %12.4e %6.2f\n",
                                      c.c_str(), eta, static_cast<long long>(np), static_cast<long long>(r.unknowns),
                                      static_cast<long long>(r.nnz), s.c_str(), r.threads,
                                      sphaml::solver::to_string(r.report.status), r.report.iterations,
                                      r.report.solve_seconds, r.error.linf, r.error.l2, order);
                        std::fputs(line, stdout);
                        std::fflush(stdout);
                        md << "| " << c << " | " << eta << " | " << np << " | " << r.unknowns << " | " << r.nnz
                           << " | " << s << " | " << r.threads << " | " << sphaml::solver::to_string(r.report.status)
                           << " | " << r.report.iterations << " | " << r.report.solve_seconds << " | "
                           << r.error.linf << " | " << r.error.l2 << " | "
                           << (prev_linf > 0.0 ? std::to_string(order) : std::string("-")) << " |\n";
                        prev_linf = r.error.linf;
                    }
                }
        std::filesystem::create_directories(out_dir);
        const std::string final_path = out_dir + "/summary.md", tmp_path = final_path + ".tmp";
        {
            std::ofstream f(tmp_path);
            f << "# sphaml study: single-level and AML solvers\n\n" << md.str();
            if (!f) throw sphaml::io_error("cannot write " + tmp_path);
        }
        std::filesystem::rename(tmp_path, final_path);
        if (!quiet) std::fprintf(stderr, "[study] wrote %s\n", final_path.c_str());
        return 0;
    });
}
