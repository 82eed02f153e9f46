// sphaml-timestep: implicit heat steps on particles carried by a prescribed vortex (LeVeque's
// single vortex, which vanishes on the walls), with each
// policy of keeping the multigrid hierarchy from step to step measured side by side.
//   per policy   the mean and median seconds of setup + solve per step, iterations per step,
//                fresh setups, the most iterations above the fresh policy's at the same step,
//                the error at the end, and the peak memory (each policy in a process of its own)
//   --order      the error against the manufactured solution at dt, dt/2, dt/4 to the same end
//                time, and the temporal orders it gives
//   --out F.h5   positions, psi and the error every --out-every steps (in a run of its own,
//                not measured), with an XDMF sidecar (F.xdmf) that ParaView plays as an animation
// Markdown on stdout; --json FILE writes every step of every policy (for
// bench/scripts/plot_timestep.py), to a temporary name renamed at the end.

#include <omp.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <sphaml/io/hdf5_file.hpp>
#include <sphaml/io/xdmf.hpp>
#include <sphaml/transient/heat_stepper.hpp>
#include <sphaml/transient/manufactured_heat.hpp>

#include "cli_common.hpp"
#include "text_format.hpp"

#ifdef SPHAML_HAVE_HYPRE
#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/hypre_system.hpp>
#endif

#include "sphaml_git_revision.h" // SPHAML_GIT_REVISION, written at every build

namespace {

using namespace sphaml;
using namespace sphaml_tools;

/// The manufactured fields, chosen at run time (one type, so one stepper per operator and
/// dimension is compiled).
struct tool_field {
    int kind = 0; // 0 quadratic, 1 trig, 2 decay

    template <class X, class T>
    T operator()(const X& x, T t) const
    {
        using std::cos;
        using std::exp;
        using std::sin;
        constexpr std::size_t dim = std::tuple_size_v<X>;
        const double pi = 3.14159265358979323846;
        if (kind == 0) return cos(3.0 * t) * (x[0] * x[0] + 2.0 * x[1] * x[1] + x[0] * x[1]) + x[0];
        T v = kind == 1 ? exp(-1.0 * t) : exp(-static_cast<double>(dim) * pi * pi * t);
        for (std::size_t a = 0; a < dim; ++a) v = v * (kind == 1 ? sin(pi * x[a]) : cos(pi * x[a]));
        if (kind == 1) v = v + x[0] * x[1] * (1.0 + t);
        return v;
    }
};

/// k = 1 + x y / 2 (switched on by --conductivity).
struct tool_conductivity {
    template <class X>
    auto operator()(const X& x) const
    {
        return 1.0 + 0.5 * x[0] * x[1];
    }
};

struct options {
    std::string scene = "trig", walls = "dirichlet", laplacian = "lsq2", scheme = "bdf2";
    std::vector<std::string> policies;
    int dim = 2, steps = 20, threads = 1, out_every = 10;
    std::int64_t np = 64;
    double dt = 1e-3, speed = 0.5, tol = 1e-12;
    bool conductivity = false, order = false;
    std::string json, out;
};

/// One step as the tool reports it.
struct step_row {
    std::int64_t step = 0;
    double time = 0.0;
    int iterations = 0;
    double move = 0.0, assembly = 0.0, setup = 0.0, solve = 0.0, error = 0.0;
    std::string reuse, reason, status;
};

/// One policy's run.
struct policy_run {
    std::string policy;
    std::vector<step_row> steps;
    double peak_rss_mb = 0.0;
    std::int64_t unknowns = 0;
};

#ifdef SPHAML_HAVE_HYPRE
/// A whole serial system as hypre_system takes a rank's part: one rank owns every row.
struct whole_system {
    const sph::linear_system<double, std::int32_t>& local;
    std::int64_t first_row() const { return 0; }
    std::int64_t owned_rows() const { return local.unknowns(); }
    std::int64_t global_rows() const { return local.unknowns(); }
    std::int32_t owned_unknown(std::int64_t r) const { return static_cast<std::int32_t>(r); }
    std::int64_t global_index(std::int32_t u) const { return u; }
};
constexpr bool with_hypre = true;
#else
constexpr bool with_hypre = false;
#endif

transient::reuse_policy parse_policy(const std::string& s)
{
    if (s == "hypre") {
        if (!with_hypre) throw invalid_parameter("--reuse hypre: this build has no hypre (install libhypre-dev)");
        return transient::reuse_policy::fresh; // sphaml's fresh steps carry the state; hypre solves them too
    }
    for (const auto p : {transient::reuse_policy::fresh, transient::reuse_policy::interpolation,
                         transient::reuse_policy::splitting, transient::reuse_policy::hierarchy,
                         transient::reuse_policy::automatic})
        if (s == transient::to_string(p)) return p;
    throw invalid_parameter("--reuse: '" + s + "', expected fresh, interpolation, splitting, hierarchy or auto");
}

template <int Dim>
using motion_t = transient::single_vortex<double, Dim>; // no slip: it suits every kind of wall
template <int Dim>
using scene_t = transient::manufactured_heat<double, Dim, tool_field, tool_conductivity, motion_t<Dim>>;

template <int Dim>
scene_t<Dim> make_scene(const options& o)
{
    const int kind = o.scene == "quadratic" ? 0 : o.scene == "trig" ? 1 : 2;
    scene_t<Dim> s(o.scene + (Dim == 3 ? "-3D" : ""), tool_field{kind}, tool_conductivity{}, motion_t<Dim>{o.speed},
                   o.conductivity);
    if (o.walls == "mixed") s.set_neumann([](const sph::point<double, Dim>& x) { return x[0] == 1.0; });
    if (o.walls == "insulated") s.set_neumann([](const sph::point<double, Dim>&) { return true; });
    return s;
}

/// The snapshots of --out: written as they come into F.h5.tmp, renamed at the end.
class snapshot_file {
public:
    snapshot_file(std::string path, int dim) : path_(std::move(path)), dim_(dim)
    {
        if (!path_.empty()) file_ = std::make_unique<io::file>(path_ + ".tmp", io::file::mode::create);
    }
    ~snapshot_file()
    {
        if (file_) { // not finished: no half-written file is left behind
            file_.reset();
            std::error_code ignored;
            std::filesystem::remove(path_ + ".tmp", ignored);
        }
    }
    template <class Stepper>
    void write(const Stepper& s)
    {
        if (!file_) return;
        char name[32];
        std::snprintf(name, sizeof name, "step_%06lld", static_cast<long long>(s.steps()));
        const io::group g = file_->root().create_group(name);
        const auto& p = s.particles();
        const char* axes[] = {"x", "y", "z"};
        for (int a = 0; a < dim_; ++a) g.write(axes[a], p.coordinate(a));
        std::vector<double> exact(p.size()), error(p.size());
        for (std::size_t i = 0; i < p.size(); ++i) {
            exact[i] = s.scene().exact(p.point(i), s.time());
            error[i] = s.field()[i] - exact[i];
        }
        g.write("psi", s.field());
        g.write("exact", exact);
        g.write("error", error);
        g.attribute("time", static_cast<double>(s.time()));
        grids_.push_back({name, "/" + std::string(name), static_cast<std::int64_t>(p.size()), {"psi", "exact", "error"},
                          "", dim_});
        times_.push_back(static_cast<double>(s.time()));
    }
    void finish()
    {
        if (!file_) return;
        file_->close();
        file_.reset();
        std::filesystem::rename(path_ + ".tmp", path_);
        const std::filesystem::path h5(path_);
        io::write_xdmf_series(std::filesystem::path(path_).replace_extension(".xdmf").string(),
                              h5.filename().string(), grids_, times_);
    }

private:
    std::string path_;
    int dim_;
    std::unique_ptr<io::file> file_;
    std::vector<io::xdmf_grid> grids_;
    std::vector<double> times_;
};

/// Runs one policy (or, for --order, the fresh policy at one dt) and returns its steps.
template <int Dim, class Laplacian>
policy_run run_policy(const options& o, const std::string& policy, double dt, int steps, bool snapshots)
{
    transient::heat_stepper_params prm;
    prm.dt = dt;
    prm.scheme = o.scheme == "euler" ? transient::time_scheme::implicit_euler : transient::time_scheme::bdf2;
    prm.reuse = parse_policy(policy);
    prm.solver.tolerance = o.tol;
    transient::heat_stepper<double, Dim, scene_t<Dim>, Laplacian, motion_t<Dim>> stepper(
        sph::make_uniform_lattice<double, Dim>(o.np), make_scene<Dim>(o), Laplacian{}, prm, motion_t<Dim>{o.speed});
    struct hypre_step {
        int iterations = 0;
        double setup = 0.0, solve = 0.0;
    } hypre;
#ifdef SPHAML_HAVE_HYPRE
    // hypre BoomerAMG set up afresh on every step's matrix (its only choice), from the same guess:
    // HMIS, extended+i (P_max 4), V(1,1) hybrid Gauss-Seidel, as sphaml's fast configuration;
    // FlexGMRES for the least-squares matrix, PCG for Brookshaw's.
    std::vector<double> hypre_x;
    if (policy == "hypre")
        stepper.observe([&](const auto& sys, const std::vector<double>& guess) {
            mpi::hypre_system hs(MPI_COMM_SELF, whole_system{sys});
            hs.set_solution(guess);
            mpi::boomeramg_params amg;
            amg.split = aml::split_kind::hmis;
            amg.interpolation = aml::interpolation_kind::extended_i;
            amg.p_max = 4;
            amg.nu1 = amg.nu2 = 1;
            solver::solve_report r;
            if (o.laplacian == "lsq2") {
                mpi::gmres_stopping stop;
                stop.tolerance = o.tol;
                r = mpi::boomeramg_flexgmres(hs, amg, stop);
            } else {
                mpi::pcg_stopping stop;
                stop.tolerance = o.tol;
                r = mpi::boomeramg_pcg(hs, amg, stop);
            }
            if (!r.converged())
                throw sphaml::error("hypre on step " + std::to_string(stepper.steps() + 1) + " ended " +
                                    solver::to_string(r.status) + ": " + r.message);
            hypre = {r.iterations, r.setup_seconds, r.solve_seconds};
            hypre_x = hs.solution_values();
        });
#endif
    snapshot_file out(snapshots ? o.out : std::string(), Dim);
    out.write(stepper);
    policy_run run;
    run.policy = policy;
    for (int n = 0; n < steps; ++n) {
        const auto r = stepper.step();
        if (!r.solve.converged())
            throw sphaml::error("step " + std::to_string(r.step) + " (policy " + policy + ") ended " +
                                solver::to_string(r.solve.status) + ": " + r.solve.message);
        run.unknowns = r.unknowns;
        run.steps.push_back({r.step, r.time, r.solve.iterations, r.move_seconds, r.assembly_seconds, r.setup_seconds,
                             r.solve_seconds, r.error_relative, solver::to_string(r.reuse), r.reason,
                             solver::to_string(r.solve.status)});
#ifdef SPHAML_HAVE_HYPRE
        if (policy == "hypre") { // the row is hypre's solve of this step's system; its ψ agrees with sphaml's
            const auto* sys = stepper.last_system();
            double d = 0.0, size = 0.0;
            for (std::size_t k = 0; k < hypre_x.size(); ++k) {
                const double v = stepper.field()[sys->particle_of_unknown[k]];
                d = std::max(d, std::abs(hypre_x[k] - v));
                size = std::max(size, std::abs(v));
            }
            if (!(d <= 1e-8 * size))
                throw sphaml::error("hypre's solution of step " + std::to_string(r.step) + " differs from sphaml's by " +
                                    to_text(d) + " (max |psi| " + to_text(size) + ")");
            auto& row = run.steps.back();
            row.iterations = hypre.iterations;
            row.setup = hypre.setup;
            row.solve = hypre.solve;
            row.reason = "hypre BoomerAMG, a fresh setup on every step";
        }
#endif
        if (snapshots && (r.step % o.out_every == 0 || n + 1 == steps)) out.write(stepper);
    }
    out.finish();
    run.peak_rss_mb = peak_rss_mb();
    return run;
}

template <class Laplacian2, class Laplacian3>
policy_run run_any(const options& o, const std::string& policy, double dt, int steps, bool snapshots)
{
    return o.dim == 3 ? run_policy<3, Laplacian3>(o, policy, dt, steps, snapshots)
                      : run_policy<2, Laplacian2>(o, policy, dt, steps, snapshots);
}

policy_run run_case(const options& o, const std::string& policy, double dt, int steps, bool snapshots)
{
    if (o.laplacian == "brookshaw")
        return run_any<sph::brookshaw_laplacian<>, sph::brookshaw_laplacian<sph::quintic_spline<double, 3>>>(
            o, policy, dt, steps, snapshots);
    return run_any<sph::least_squares_laplacian<>, sph::least_squares_laplacian<sph::quintic_spline<double, 3>>>(
        o, policy, dt, steps, snapshots);
}

std::string row_json(const step_row& s)
{
    json_object j;
    j.add("step", s.step).add("time", s.time).add("iterations", s.iterations).add("move_seconds", s.move)
        .add("assembly_seconds", s.assembly).add("setup_seconds", s.setup).add("solve_seconds", s.solve)
        .add("error_relative", s.error).add("reuse", s.reuse).add("reason", s.reason).add("status", s.status);
    return j.str();
}

std::string run_json(const policy_run& r)
{
    json_object j;
    std::string steps = "[";
    for (std::size_t k = 0; k < r.steps.size(); ++k) {
        if (k) steps += ','; // appended apart: GCC 12's -Wrestrict misfires on "," + std::string&&
        steps += row_json(r.steps[k]);
    }
    j.add("policy", r.policy).add("unknowns", r.unknowns).add("peak_rss_mb", r.peak_rss_mb).add_json("steps", steps + "]");
    return j.str();
}

/// Runs `body` in a child process (so that its peak memory is its own) and returns its text;
/// a failure in the child comes back as the same kind of error with its message.
std::string in_child(const std::function<std::string()>& body)
{
    int fd[2];
    if (pipe(fd) != 0) throw sphaml::error(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = fork();
    if (pid < 0) throw sphaml::error(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        close(fd[0]);
        int code = 0;
        std::string text;
        try {
            text = body();
        } catch (const std::exception& e) {
            code = dynamic_cast<const invalid_parameter*>(&e) ? 2 : 1;
            text = e.what();
        } catch (...) {
            code = 1;
            text = "a measured run failed with an exception of unknown type";
        }
        for (std::size_t done = 0; done < text.size();) {
            const ssize_t w = ::write(fd[1], text.data() + done, text.size() - done);
            if (w <= 0) _exit(1);
            done += static_cast<std::size_t>(w);
        }
        close(fd[1]);
        _exit(code);
    }
    close(fd[1]);
    std::string text;
    char buf[65536];
    for (ssize_t r; (r = ::read(fd[0], buf, sizeof buf)) > 0;) text.append(buf, static_cast<std::size_t>(r));
    close(fd[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    if (WIFEXITED(status) && WEXITSTATUS(status) == 2) throw invalid_parameter(text);
    if (WIFSIGNALED(status)) throw sphaml::error("a measured run ended by signal " + std::to_string(WTERMSIG(status)));
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        throw sphaml::error(text.empty() ? "a measured run failed without a message" : text);
    return text;
}

/// A run's figures, kept in the parent as numbers: the child sends them as one line per step.
std::string run_lines(const policy_run& r)
{
    std::ostringstream s;
    s.precision(17);
    s << r.policy << ' ' << r.unknowns << ' ' << r.peak_rss_mb << '\n';
    for (const auto& t : r.steps)
        s << t.step << ' ' << t.time << ' ' << t.iterations << ' ' << t.move << ' ' << t.assembly << ' ' << t.setup
          << ' ' << t.solve << ' ' << t.error << ' ' << t.reuse << ' ' << t.status << '\t' << t.reason << '\n';
    return s.str();
}

policy_run parse_run(const std::string& text)
{
    std::istringstream s(text);
    policy_run r;
    s >> r.policy >> r.unknowns >> r.peak_rss_mb;
    s.ignore(1);
    std::string line;
    while (std::getline(s, line)) {
        const auto tab = line.find('\t');
        std::istringstream f(line.substr(0, tab));
        step_row t;
        f >> t.step >> t.time >> t.iterations >> t.move >> t.assembly >> t.setup >> t.solve >> t.error >> t.reuse >>
            t.status;
        t.reason = tab == std::string::npos ? "" : line.substr(tab + 1);
        r.steps.push_back(t);
    }
    return r;
}


} // namespace

int main(int argc, char** argv)
{
    CLI::App app{"sphaml-timestep: implicit heat steps on moving particles, and what each policy of keeping the "
                 "hierarchy costs"};
    options o;
    std::string policies = "all";
    app.add_option("--scene", o.scene,
                   "manufactured field: trig (default: e^-t prod sin(pi x_a) + x y (1 + t)), quadratic (cos 3t (x^2 + "
                   "2y^2 + xy) + x, exact in space for lsq2: the time error alone) or decay (e^(-d pi^2 t) prod "
                   "cos(pi x_a), the slowest mode of an insulated box)")
        ->check(CLI::IsMember({"trig", "quadratic", "decay"}));
    app.add_option("--walls", o.walls, "dirichlet (default), mixed (Neumann on x = 1) or insulated (Neumann everywhere)")
        ->check(CLI::IsMember({"dirichlet", "mixed", "insulated"}));
    app.add_flag("--conductivity", o.conductivity, "k = 1 + xy/2 instead of 1");
    app.add_option("--dim", o.dim, "2 (default) or 3")->check(CLI::IsMember({2, 3}));
    app.add_option("--np", o.np, "particle spacings per side (default 64)")
        ->check(CLI::Range(std::int64_t{4}, std::int64_t{4096}));
    app.add_option("--dt", o.dt, "step size (default 1e-3)")->check(CLI::PositiveNumber);
    app.add_option("--steps", o.steps, "steps (default 20)")->check(CLI::Range(1, 1000000));
    app.add_option("--scheme", o.scheme, "bdf2 (default) or euler")->check(CLI::IsMember({"bdf2", "euler"}));
    app.add_option("--speed", o.speed, "single-vortex speed U (default 0.5; 0: fixed particles)")->check(CLI::Range(0.0, 100.0));
    app.add_option("--operator", o.laplacian, "lsq2 (default) or brookshaw")->check(CLI::IsMember({"lsq2", "brookshaw"}));
    app.add_option("--reuse", policies,
                   "comma-separated policies, or all (default): fresh, interpolation, splitting, hierarchy, auto, "
                   "and hypre (BoomerAMG set up afresh on the same systems, where the build has hypre)");
    app.add_option("--threads", o.threads, "OpenMP threads (default 1)")->check(CLI::Range(1, 4096));
    app.add_option("--tol", o.tol, "the inner solve's tolerance (default 1e-12)")->check(CLI::PositiveNumber);
    app.add_flag("--order", o.order, "also the error at dt, dt/2 and dt/4 to the same end time, and the orders");
    app.add_option("--out", o.out, "HDF5 file of the first policy's steps, with an XDMF sidecar beside it");
    app.add_option("--out-every", o.out_every, "steps between snapshots (default 10)")->check(CLI::Range(1, 1000000));
    app.add_option("--json", o.json, "every step of every policy as JSON");
    return run_tool("sphaml-timestep", app, argc, argv, [&] {
        if (policies == "all") policies = with_hypre ? "fresh,interpolation,splitting,hierarchy,auto,hypre"
                                                     : "fresh,interpolation,splitting,hierarchy,auto";
        o.policies.clear();
        std::stringstream list(policies);
        for (std::string p; std::getline(list, p, ',');) {
            parse_policy(p); // names the bad one
            o.policies.push_back(p);
        }
        if (o.policies.empty()) throw invalid_parameter("--reuse: no policy given");
        if (!o.out.empty() && std::filesystem::path(o.out).extension() != ".h5")
            throw invalid_parameter("--out " + o.out + ": expected a file name ending in .h5");
        std::vector<policy_run> runs;
        for (const std::string& p : o.policies) {
            runs.push_back(parse_run(in_child([&] {
                omp_set_num_threads(o.threads);
#ifdef SPHAML_HAVE_HYPRE
                if (p == "hypre") {
                    MPI_Init(nullptr, nullptr);
                    HYPRE_Init();
                    auto text = run_lines(run_case(o, p, o.dt, o.steps, false));
                    HYPRE_Finalize();
                    MPI_Finalize();
                    return text;
                }
#endif
                return run_lines(run_case(o, p, o.dt, o.steps, false));
            })));
        }
        if (!o.out.empty()) // the snapshots in a run of their own, so that no measured run writes files
            in_child([&] {
                omp_set_num_threads(o.threads);
                run_case(o, o.policies.front() == "hypre" ? "fresh" : o.policies.front(), o.dt, o.steps, true);
                return std::string();
            });
        const policy_run* fresh = nullptr;
        for (const auto& r : runs)
            if (r.policy == "fresh") fresh = &r;

        std::ostringstream md;
        md << "# Heat steps on moving particles: " << o.scene << (o.dim == 3 ? "-3D" : "") << ", walls " << o.walls
           << (o.conductivity ? ", k = 1 + xy/2" : "") << ", Np " << o.np << ", " << runs.front().unknowns
           << " unknowns, " << o.laplacian << ", " << o.scheme << ", dt " << o.dt << ", " << o.steps
           << " steps, single vortex U = " << o.speed << ", " << o.threads << " thread(s)\n\nRevision " << SPHAML_GIT_REVISION
           << "; the inner solve poisson_solver (auto) to " << o.tol
           << "; seconds per step are setup + solve (the assembly and the motion are the same in every policy and "
              "reported apart); each policy in a process of its own.\n\n"
           << "| policy | mean s/step | median s/step | vs fresh | mean setup s | mean solve s | iterations mean / max "
              "| most above fresh | fresh setups | assembly s/step | error at end | peak RSS MiB |\n"
           << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
        double fresh_mean = 0.0;
        if (fresh)
            for (const auto& s : fresh->steps) fresh_mean += (s.setup + s.solve) / static_cast<double>(fresh->steps.size());
        json_object j;
        j.add("revision", SPHAML_GIT_REVISION).add("scene", o.scene).add("walls", o.walls)
            .add("conductivity", o.conductivity).add("dim", o.dim).add("np", o.np).add("dt", o.dt).add("steps", o.steps)
            .add("scheme", o.scheme).add("speed", o.speed).add("operator", o.laplacian).add("threads", o.threads)
            .add("tolerance", o.tol);
        std::string runs_json = "[";
        for (const auto& r : runs) {
            std::vector<double> per_step;
            double setup = 0.0, solve = 0.0, assembly = 0.0, it_sum = 0.0;
            int it_max = 0, fresh_setups = 0, above = 0;
            for (std::size_t k = 0; k < r.steps.size(); ++k) {
                const auto& s = r.steps[k];
                per_step.push_back(s.setup + s.solve);
                setup += s.setup;
                solve += s.solve;
                assembly += s.assembly + s.move;
                it_sum += s.iterations;
                it_max = std::max(it_max, s.iterations);
                fresh_setups += s.reuse == "none" ? 1 : 0;
                if (fresh) above = std::max(above, s.iterations - fresh->steps[k].iterations);
            }
            const double n = static_cast<double>(r.steps.size());
            const double mean = (setup + solve) / n;
            md << "| " << r.policy << " | " << fmt("%.4g", mean) << " | " << fmt("%.4g", median(per_step)) << " | "
               << (fresh ? fmt("%.3f", mean / fresh_mean) : std::string("-")) << " | " << fmt("%.3g", setup / n)
               << " | " << fmt("%.3g", solve / n) << " | " << fmt("%.1f", it_sum / n) << " / " << it_max << " | "
               << (fresh ? std::to_string(above) : std::string("-")) << " | " << fresh_setups << " | "
               << fmt("%.3g", assembly / n) << " | " << fmt("%.3g", r.steps.back().error) << " | "
               << fmt("%.0f", r.peak_rss_mb) << " |\n";
            if (runs_json.size() > 1) runs_json += ',';
            runs_json += run_json(r);
        }
        j.add_json("policies", runs_json + "]");

        if (o.order) {
            const std::string order_policy = o.policies.front() == "hypre" ? "fresh" : o.policies.front();
            md << "\n## Temporal order, " << o.scheme << ", to t = " << o.dt * o.steps << " (policy "
               << order_policy << ")\n\n| dt | steps | error at end (max, relative) | order |\n|---|---|---|---|\n";
            std::vector<double> dts, errors;
            for (int halving = 0; halving < 3; ++halving) {
                const double dt = o.dt / std::pow(2.0, halving);
                const int steps = o.steps << halving;
                const auto r = parse_run(in_child([&] {
                    omp_set_num_threads(o.threads);
                    return run_lines(run_case(o, order_policy, dt, steps, false));
                }));
                dts.push_back(dt);
                errors.push_back(r.steps.back().error);
                md << "| " << fmt("%.4g", dt) << " | " << steps << " | " << fmt("%.4g", errors.back()) << " | "
                   << (halving ? fmt("%.2f", std::log2(errors[errors.size() - 2] / errors.back())) : std::string("-"))
                   << " |\n";
            }
            json_object ord;
            ord.add("dt", dts).add("error_relative", errors);
            j.add_json("order", ord.str());
        }
        std::cout << md.str();
        if (!o.json.empty()) write_atomically(o.json, j.str() + "\n");
        return 0;
    });
}
