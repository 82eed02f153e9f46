#pragma once
/// \file
/// Implicit time steps of the heat equation along the particles' paths,
/// dΨ/dt = ∇·(k ∇Ψ) + q: each step moves the particles, assembles (A + σ W) on the current
/// layout (A = −L of the steady assembly, W its rows' time weights, σ of the scheme), solves it
/// with `poisson_solver`, and keeps of the hierarchy what the reuse policy says.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "../core/stopwatch.hpp"
#include "../solver/poisson_solver.hpp"
#include "../sph/assembly_params.hpp"
#include "../sph/linear_system.hpp"
#include "../sph/particle_set.hpp"
#include "../sph/poisson_assembly.hpp"
#include "heat_scene.hpp"
#include "prescribed_motion.hpp"
#include "reuse_policy.hpp"
#include "time_scheme.hpp"

namespace sphaml::transient {

/// The run-time choices of a heat_stepper.
struct heat_stepper_params {
    double dt = 0.0;                          ///< the step size Δt (> 0)
    time_scheme scheme = time_scheme::bdf2;   ///< implicit Euler or BDF2
    reuse_policy reuse = reuse_policy::automatic; ///< what each step keeps of the hierarchy
    automatic_reuse_params automatic{};      ///< the rule of reuse_policy::automatic
    solver::poisson_solver_options solver{}; ///< the inner solve's options (tolerance, configuration, …)
    sph::assembly_params assembly{};         ///< the assembly's (time_dependent is set by the stepper)

    /// \throws invalid_parameter naming the bad value
    void validate() const
    {
        if (!(dt > 0.0) || !std::isfinite(dt))
            throw invalid_parameter("heat_stepper: dt = " + to_text(dt) + ", expected a positive finite step");
        const auto s = static_cast<int>(scheme);
        if (s < 0 || s > static_cast<int>(time_scheme::bdf2))
            throw invalid_parameter("heat_stepper: scheme = " + std::to_string(s) + ", expected euler or bdf2");
        const auto r = static_cast<int>(reuse);
        if (r < 0 || r > static_cast<int>(reuse_policy::automatic))
            throw invalid_parameter("heat_stepper: reuse = " + std::to_string(r) + ", expected a reuse_policy");
        automatic.validate();
        solver.validate();
    }
};

/// What one step did.
struct step_report {
    std::int64_t step = 0;   ///< 1 for the first step
    double time = 0.0;       ///< tⁿ⁺¹, the time the step reached
    time_scheme scheme = time_scheme::implicit_euler; ///< the scheme it used (BDF2's first step is Euler)
    std::int64_t unknowns = 0; ///< rows of its system
    solver::hierarchy_reuse reuse = solver::hierarchy_reuse::none; ///< what it kept of the hierarchy
    std::string reason;      ///< why
    solver::solve_report solve; ///< the inner solve (status, iterations, history)
    /// Wall-clock seconds: moving the particles, assembling the step's system, the hierarchy's
    /// setup or renewal (and a repeated one), the solve (and a repeated one).
    ///@{
    double move_seconds = 0.0, assembly_seconds = 0.0, setup_seconds = 0.0, solve_seconds = 0.0;
    ///@}
    /// max |ψ − Ψ| over the particles at tⁿ⁺¹, and that over max |Ψ| (NaN without an exact Ψ).
    ///@{
    double error_max = std::numeric_limits<double>::quiet_NaN();
    double error_relative = std::numeric_limits<double>::quiet_NaN();
    ///@}
};

/// Steps a transient heat scene on particles that move with `Motion`.
/// \tparam Scene     a transient heat scene (heat_scene.hpp)
/// \tparam Laplacian as assemble_poisson takes it (Brookshaw or least squares)
/// \tparam Motion    fixed_particles or a prescribed velocity (prescribed_motion.hpp)
/// \code
///   transient::heat_stepper_params prm;
///   prm.dt = 1e-3;
///   transient::heat_stepper<double, 2, decltype(scene), sph::least_squares_laplacian<>, transient::vortex<>>
///       stepper(sph::make_uniform_lattice<double>(64), scene, {}, prm, transient::vortex<>{0.5});
///   for (int n = 0; n < 100; ++n) { const auto r = stepper.step(); /* r.solve.converged(), r.error_max */ }
/// \endcode
template <class Scalar, int Dim, class Scene, class Laplacian, class Motion = fixed_particles<Scalar, Dim>,
          class Index = std::int32_t>
class heat_stepper {
    static_assert(heat_scene<Scene, Scalar, static_cast<std::size_t>(Dim)>,
                  "heat_stepper: Scene is not a transient heat scene (transient/heat_scene.hpp)");

public:
    /// The particles.
    using particles_type = sph::particle_set<Scalar, Dim>;
    /// The step's linear system.
    using system_type = sph::linear_system<Scalar, Index>;

    /// Starts at t = 0 with ψ = the scene's initial value at every particle.
    /// \throws invalid_parameter for bad parameters; invalid_particles for a non-finite initial value
    heat_stepper(particles_type particles, Scene scene, Laplacian laplacian, heat_stepper_params prm,
                 Motion motion = {})
        : particles_(std::move(particles)), scene_(std::move(scene)), laplacian_(std::move(laplacian)),
          motion_(std::move(motion)), prm_(std::move(prm))
    {
        prm_.validate();
        prm_.assembly.time_dependent = true;
        psi_.resize(particles_.size());
        for (std::size_t p = 0; p < psi_.size(); ++p) {
            psi_[p] = static_cast<Scalar>(scene_.initial_value(particles_.point(p)));
            if (!math::isfinite(psi_[p]))
                throw invalid_particles("heat_stepper: the initial value of scene '" + scene_.name() +
                                        "' at particle " + std::to_string(p) + " is " + to_text(psi_[p]) +
                                        ", expected a finite value");
        }
    }

    /// One step from tⁿ to tⁿ⁺¹ = tⁿ + Δt. The state advances whatever the solve's status,
    /// which the report gives: a caller that needs every step converged checks
    /// `report.solve.converged()`. A step that throws leaves the state at tⁿ (the particles
    /// where they were; the next step sets up afresh).
    /// \throws invalid_particles when the motion carries a particle through a wall, and as
    ///         assemble_poisson; invalid_parameter when the motion moves past a Neumann wall
    step_report step()
    {
        step_report rep;
        rep.step = steps_ + 1;
        const auto dt = static_cast<Scalar>(prm_.dt);
        const Scalar t1 = time_ + dt;
        rep.time = static_cast<double>(t1);
        stopwatch clock;
        require_still_walls(t1);
        particles_type moved = particles_;
        advect(moved, motion_, time_, dt);
        rep.move_seconds = clock.lap();

        auto sys = std::make_unique<system_type>(
            sph::assemble_poisson<Index>(moved, frozen_scene<Scene, Scalar, Dim>(scene_, t1), laplacian_, prm_.assembly));
        const step_coefficients c = step_coefficients::of(prm_.scheme, prm_.dt, has_previous_);
        rep.scheme = c.previous != 0.0 ? time_scheme::bdf2 : time_scheme::implicit_euler;
        add_time_term(*sys, c);
        rep.assembly_seconds = clock.lap();
        rep.unknowns = static_cast<std::int64_t>(sys->unknowns());

        // The guess: ψ extrapolated along its history at the particle, quadratically once two
        // earlier values are there (an error of O(Δt³) to start from, one or two iterations
        // fewer than the linear guess's O(Δt²) to the same residual).
        std::vector<Scalar> x(sys->particle_of_unknown.size());
        const bool quadratic = has_previous_ && !earlier_.empty();
        for (std::size_t k = 0; k < x.size(); ++k) {
            const std::size_t p = sys->particle_of_unknown[k];
            if (quadratic) x[k] = Scalar(3) * (psi_[p] - previous_[p]) + earlier_[p];
            else x[k] = has_previous_ ? Scalar(2) * psi_[p] - previous_[p] : psi_[p];
        }
        if (observer_) observer_(*sys, x);
        double setup_lap = 0.0, solve_lap = 0.0; // of the setup and the solve that made ψⁿ⁺¹
        try {
            choose_reuse(rep);
            set_up(*sys, rep);
            setup_lap = clock.lap();
            rep.setup_seconds = setup_lap;
            const std::vector<Scalar> guess = x;
            rep.solve = solver_->solve(sys->rhs, x);
            solve_lap = clock.lap();
            rep.solve_seconds = solve_lap;
            if (!rep.solve.converged() && rep.reuse != solver::hierarchy_reuse::none) {
                rep.reason += "; the solve on the kept hierarchy ended " + std::string(to_string(rep.solve.status)) +
                              ", so it was repeated on a fresh setup";
                rep.reuse = solver::hierarchy_reuse::none;
                solver_ = std::make_unique<solver::poisson_solver<Scalar, Index>>(sys->matrix, prm_.solver);
                setup_lap = clock.lap();
                rep.setup_seconds += setup_lap;
                x = guess;
                rep.solve = solver_->solve(sys->rhs, x);
                solve_lap = clock.lap();
                rep.solve_seconds += solve_lap;
            }
        } catch (...) {
            solver_.reset(); // it may reference *sys, which goes now
            throw;
        }
        rep.solve.setup_seconds = rep.setup_seconds;
        rep.solve.warnings = sys->warnings;

        system_ = std::move(sys); // the solver references its matrix
        particles_ = std::move(moved);
        earlier_ = std::move(previous_);
        previous_ = std::move(psi_);
        psi_ = system_->full_field(x);
        time_ = t1;
        ++steps_;
        has_previous_ = true;
        measure_error(rep);
        account(rep, setup_lap, solve_lap);
        return rep;
    }

    /// Another layout from now on (particles that entered or left): its field `psi`, one value
    /// per particle. The next step sets up afresh and, its history lost, takes an Euler step.
    /// \throws invalid_particles when psi has not one finite value per particle
    void replace_particles(particles_type particles, std::vector<Scalar> psi)
    {
        if (psi.size() != particles.size())
            throw invalid_particles("heat_stepper::replace_particles: " + std::to_string(psi.size()) +
                                    " values for " + std::to_string(particles.size()) + " particles");
        for (std::size_t p = 0; p < psi.size(); ++p)
            if (!math::isfinite(psi[p]))
                throw invalid_particles("heat_stepper::replace_particles: value of particle " + std::to_string(p) +
                                        " is " + to_text(psi[p]) + ", expected a finite value");
        replaced_ = particles.size() != particles_.size() ? "the layout was replaced (" +
                                                                std::to_string(particles_.size()) + " particles, now " +
                                                                std::to_string(particles.size()) + ")"
                                                          : "the layout was replaced";
        particles_ = std::move(particles);
        psi_ = std::move(psi);
        previous_.clear();
        earlier_.clear();
        has_previous_ = false;
    }

    /// Calls `f(system, guess)` on every step's system (A + σ W, its right-hand side) and the
    /// initial guess its solve starts from, before the solve: to solve the same systems with
    /// another solver (sphaml-timestep's comparison with hypre), or to keep them.
    void observe(std::function<void(const system_type& system, const std::vector<Scalar>& guess)> f)
    {
        observer_ = std::move(f);
    }

    /// The particles where they are now.
    const particles_type& particles() const { return particles_; }
    /// ψ at every particle at time().
    const std::vector<Scalar>& field() const { return psi_; }
    /// tⁿ.
    Scalar time() const { return time_; }
    /// Steps taken.
    std::int64_t steps() const { return steps_; }
    /// The scene.
    const Scene& scene() const { return scene_; }
    /// The parameters (with assembly.time_dependent set).
    const heat_stepper_params& parameters() const { return prm_; }
    /// The last step's system (null before the first).
    const system_type* last_system() const { return system_.get(); }
    /// The inner solver of the last step (null before the first).
    const solver::poisson_solver<Scalar, Index>* inner_solver() const { return solver_.get(); }

private:
    /// (A + σ W) ψ = b + W (a₀ ψⁿ + a₁ ψⁿ⁻¹)/Δt at the unknowns' particles.
    void add_time_term(system_type& sys, const step_coefficients& c) const
    {
        auto& values = sys.matrix.values();
        const auto& diag = sys.matrix.diagonal();
        for (std::size_t k = 0; k < sys.particle_of_unknown.size(); ++k) {
            const Scalar w = sys.time_weight[k];
            if (w == Scalar(0)) continue;
            const std::size_t p = sys.particle_of_unknown[k];
            values[static_cast<std::size_t>(diag[k])] += static_cast<Scalar>(c.sigma) * w;
            Scalar history = static_cast<Scalar>(c.current) * psi_[p];
            if (c.previous != 0.0) history += static_cast<Scalar>(c.previous) * previous_[p];
            sys.rhs[k] += w * history / static_cast<Scalar>(prm_.dt);
        }
    }

    /// A Neumann wall particle is an unknown that stays where the wall is: its temperature
    /// travels with it only where the flow does not move past it (no slip).
    /// \throws invalid_parameter when the motion moves at a Neumann wall particle
    void require_still_walls(Scalar t1) const
    {
        if constexpr (requires(const Scene& s, const sph::point<Scalar, Dim>& x) {
                          { s.is_neumann(x) } -> std::convertible_to<bool>;
                      }) {
            if (!motion_.moves()) return;
            auto speed = [&](std::size_t p, Scalar t) {
                const auto u = motion_.velocity(particles_.point(p), t);
                Scalar s = Scalar(0);
                for (const Scalar c : u) s = std::max(s, std::abs(c));
                return s;
            };
            Scalar fastest = Scalar(0);
            for (std::size_t p = 0; p < particles_.size(); ++p)
                if (!particles_.is_boundary(p)) fastest = std::max(fastest, speed(p, time_));
            for (std::size_t p = 0; p < particles_.size(); ++p) {
                if (!particles_.is_boundary(p) || !scene_.is_neumann(particles_.point(p))) continue;
                const Scalar s = std::max(speed(p, time_), speed(p, t1));
                if (s > Scalar(1e-10) * fastest)
                    throw invalid_parameter("heat_stepper: motion '" + motion_.name() + "' moves at " + to_text(s) +
                                            " past the Neumann wall particle " + std::to_string(p) + " at " +
                                            sph::detail::point_text(particles_.point(p)) +
                                            "; a wall particle stays, so its temperature travels with it only where "
                                            "the flow vanishes (no slip: transient::single_vortex), or make that "
                                            "wall Dirichlet");
            }
        }
    }

    /// What this step keeps, and why.
    void choose_reuse(step_report& rep) const
    {
        using solver::hierarchy_reuse;
        rep.reuse = hierarchy_reuse::none;
        if (!solver_) {
            rep.reason = steps_ == 0 ? "the first step: nothing to reuse"
                                     : "no hierarchy to reuse (the previous step failed): a fresh setup";
            return;
        }
        if (!replaced_.empty()) {
            rep.reason = replaced_ + ": a fresh setup";
            return;
        }
        switch (prm_.reuse) {
        case reuse_policy::fresh: rep.reason = "policy fresh"; return;
        case reuse_policy::interpolation:
            rep.reuse = hierarchy_reuse::interpolation;
            rep.reason = "policy interpolation: P and R kept";
            return;
        case reuse_policy::splitting:
            rep.reuse = hierarchy_reuse::splitting;
            rep.reason = "policy splitting: the C/F splitting kept";
            return;
        case reuse_policy::hierarchy:
            rep.reuse = hierarchy_reuse::hierarchy;
            rep.reason = "policy hierarchy: every coarse level kept";
            return;
        case reuse_policy::automatic: break;
        }
        const auto& a = prm_.automatic;
        const int over = last_iterations_ - reference_iterations_;
        const std::string since = " since the fresh setup of step " + std::to_string(reference_step_);
        if (over > a.extra_iterations) {
            rep.reason = "auto: step " + std::to_string(steps_) + " took " + std::to_string(last_iterations_) +
                         " iterations, more than " + std::to_string(a.extra_iterations) + " above the " +
                         std::to_string(reference_iterations_) + since + ": a fresh setup";
        } else if (excess_seconds_ > a.cost_fraction * reference_setup_seconds_) {
            rep.reason = "auto: the extra iterations" + since + " cost " + to_text(excess_seconds_) +
                         " s, more than its setup's " + to_text(reference_setup_seconds_) + " s: a fresh setup";
        } else if (a.max_age > 0 && steps_ - reference_step_ + 1 > a.max_age) {
            rep.reason = "auto: " + std::to_string(a.max_age) + " steps" + since + ": a fresh setup";
        } else {
            rep.reuse = hierarchy_reuse::hierarchy;
            rep.reason = "auto: step " + std::to_string(steps_) + " took " + std::to_string(last_iterations_) +
                         " iterations (" + std::to_string(reference_iterations_) + since + "), extra cost " +
                         to_text(excess_seconds_) + " s of its setup's " + to_text(reference_setup_seconds_) +
                         " s: the hierarchy kept";
        }
    }

    /// The inner solver on the step's matrix: built, or refreshed as rep.reuse says (a refresh
    /// the configuration cannot take becomes a fresh setup, with the reason; rep.reuse then says
    /// what was done).
    void set_up(const system_type& sys, step_report& rep)
    {
        auto fresh = [&] {
            solver_ = std::make_unique<solver::poisson_solver<Scalar, Index>>(sys.matrix, prm_.solver);
            rep.reuse = solver::hierarchy_reuse::none;
        };
        if (rep.reuse == solver::hierarchy_reuse::none || !solver_) {
            fresh();
        } else {
            try {
                const auto done = solver_->refresh(sys.matrix, rep.reuse);
                if (done != rep.reuse)
                    rep.reason += std::string("; the configuration's hierarchy keeps nothing to refresh from, so ") +
                                  (done == solver::hierarchy_reuse::none ? "a fresh setup" : solver::to_string(done));
                rep.reuse = done;
            } catch (const invalid_matrix& e) {
                rep.reason += std::string("; the kept hierarchy cannot take the new matrix (") + e.what() +
                              "), so a fresh setup";
                fresh();
            }
        }
        replaced_.clear();
    }

    void measure_error(step_report& rep) const
    {
        if (!scene_.has_exact()) return;
        double e = 0.0, size = 0.0;
        for (std::size_t p = 0; p < psi_.size(); ++p) {
            const auto exact = static_cast<double>(scene_.exact(particles_.point(p), time_));
            e = std::max(e, std::abs(static_cast<double>(psi_[p]) - exact));
            size = std::max(size, std::abs(exact));
        }
        rep.error_max = e;
        rep.error_relative = size > 0.0 ? e / size : e;
    }

    /// The automatic rule's bookkeeping: the last fresh setup's iterations and prices (its own
    /// setup and solve, not a failed attempt before them), and the extra iterations since.
    void account(const step_report& rep, double setup_seconds, double solve_seconds)
    {
        last_iterations_ = rep.solve.iterations;
        if (rep.reuse == solver::hierarchy_reuse::none) {
            reference_step_ = rep.step;
            reference_iterations_ = rep.solve.iterations;
            reference_setup_seconds_ = setup_seconds;
            seconds_per_iteration_ = solve_seconds / std::max(1, rep.solve.iterations);
            excess_seconds_ = 0.0;
        } else {
            // The step after a fresh setup solves nearly its matrix from a guess as good as any
            // later one's (a fresh setup's own step may start from a worse one: the first step's
            // has no history to extrapolate): its iterations are the baseline where fewer.
            if (rep.step == reference_step_ + 1)
                reference_iterations_ = std::min(reference_iterations_, rep.solve.iterations);
            excess_seconds_ += std::max(0, rep.solve.iterations - reference_iterations_) * seconds_per_iteration_;
        }
    }

    particles_type particles_;
    Scene scene_;
    Laplacian laplacian_;
    Motion motion_;
    heat_stepper_params prm_;
    std::vector<Scalar> psi_, previous_, earlier_; // ψⁿ, ψⁿ⁻¹ and ψⁿ⁻² at every particle (the last two empty at first)
    Scalar time_ = Scalar(0);
    std::int64_t steps_ = 0;
    bool has_previous_ = false;
    std::string replaced_; // why the next step sets up afresh, after replace_particles
    std::unique_ptr<system_type> system_; // the last step's, which solver_ references
    std::unique_ptr<solver::poisson_solver<Scalar, Index>> solver_;
    std::function<void(const system_type&, const std::vector<Scalar>&)> observer_;
    // the automatic rule's state
    std::int64_t reference_step_ = 0;
    int reference_iterations_ = 0, last_iterations_ = 0;
    double reference_setup_seconds_ = 0.0, seconds_per_iteration_ = 0.0, excess_seconds_ = 0.0;
};

} // namespace sphaml::transient
