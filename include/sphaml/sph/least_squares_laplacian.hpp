#pragma once
/// \file
/// A second-order least-squares (GFD / LSMPS type) Laplacian: exact for quadratics on any
/// particle layout with enough neighbours, no particle volumes needed.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <string>
#include <vector>

#include "../core/error.hpp"
#include "../core/scalar.hpp"
#include "conductivity.hpp"
#include "particle_fields.hpp"
#include "quintic_spline.hpp"

namespace sphaml::sph {

/// For particle i with neighbours j, p_ij holds the scaled offsets ξ = (x_j − x_i)/h and their
/// quadratic monomials: in 2D (ξ, η, ξ²/2, ξη, η²/2), in 3D (ξ, η, ζ, ξ²/2, ξη, ξζ, η²/2, ηζ, ζ²/2)
/// (d gradient and d(d+1)/2 Hessian unknowns). M_i = Σ_j W_ij p_ij p_ijᵀ, c_i = M_i⁻¹ e with e
/// selecting the squares, and
///   L_i ψ = Σ_j c_ij (ψ_j − ψ_i),   c_ij = W_ij (c_iᵀ p_ij) / h².
/// For a quadratic q, ψ_j − ψ_i = p_ijᵀ g with g = (h ∇q, h² ∂²q), so
/// Σ_j W_ij (c_iᵀ p_ij)(p_ijᵀ g) = c_iᵀ M_i g = h² ∇²q: exact. The matrix is not symmetric
/// and only nearly an M-matrix (a few small positive off-diagonals under strong disorder).
/// M_i is factored by Cholesky; a pivot below `pivot_tolerance` × the largest diagonal
/// (too few or coplanar neighbours) is reported with the particle index, never inverted.
/// \tparam Kernel  quintic_spline<double, 2> (the default) or any kernel of dimension 2 or 3
template <class Kernel = quintic_spline<double, 2>>
struct least_squares_laplacian {
    /// The kernel (the weights W_ij).
    using kernel_type = Kernel;
    /// The kernel's floating-point type.
    using scalar_type = typename Kernel::scalar_type;
    /// Shorthand for scalar_type.
    using Scalar = scalar_type;
    /// Spatial dimension, the kernel's: 2 or 3.
    static constexpr int dimension = Kernel::dimension;
    static_assert(dimension == 2 || dimension == 3, "least_squares_laplacian: dimension must be 2 or 3");
    /// Size of the fit: d first and d(d+1)/2 second derivatives.
    static constexpr int unknowns = dimension + dimension * (dimension + 1) / 2;

    /// Parameters of the least-squares Laplacian.
    struct params {
        double kappa = 1.0;              ///< h = κ Δx
        double pivot_tolerance = 1e-10;  ///< relative pivot below which M_i counts as singular
        /// How a scene's conductivity enters (scenes without one never use it): the harmonic
        /// or arithmetic mean k_ij times c_ij, the interface series k_ij for materials, or
        /// k_i ∇²ψ + ∇k_i·∇ψ from the fit (gradient_fit, for a smooth k).
        conductivity_treatment conductivity = conductivity_treatment::harmonic_mean;

        /// \throws invalid_parameter when κ is not positive and finite, or pivot_tolerance is outside
        ///         (0, 1)
        void validate() const
        {
            if (!(kappa > 0.0) || !math::isfinite(kappa))
                throw invalid_parameter("least_squares_laplacian: kappa = " + to_text(kappa) +
                                        ", expected a positive finite smoothing-length factor");
            if (!(pivot_tolerance > 0.0 && pivot_tolerance < 1.0))
                throw invalid_parameter("least_squares_laplacian: pivot_tolerance = " + to_text(pivot_tolerance) +
                                        ", expected 0 < pivot_tolerance < 1");
        }
    };

    least_squares_laplacian() = default;
    /// With parameters prm.
    /// \throws invalid_parameter when prm is out of range
    explicit least_squares_laplacian(params prm) : prm_(prm) { prm_.validate(); }

    /// The parameters.
    const params& parameters() const { return prm_; }
    /// Its short name: "lsq2".
    std::string name() const { return "lsq2"; }

    /// Called once per particle set: fixes h = κ Δx from the mean spacing Δx, or takes the
    /// particles' own smoothing lengths h_i (κ is then not applied; see pair_support). The fit
    /// itself needs no volumes; where the particles carry them they scale the rows (row_scale).
    void prepare(Scalar spacing, particle_fields<Scalar> fields = {})
    {
        prm_.validate();
        h_ = static_cast<Scalar>(prm_.kappa) * spacing;
        fields_ = fields;
        if (fields_.smoothing_length) h_ = fields_.largest_smoothing_length();
        mean_volume_ = fields_.mean_volume(Scalar(1));
    }

    /// The factor row i is scaled by, V_i / V̄ (1 without per-particle volumes): the rows of a
    /// layout of several resolutions then weigh as the volumes they stand for (ψ is unchanged;
    /// the effect on AML's iterations is measured in docs/verification.md).
    Scalar row_scale(std::size_t i) const { return fields_.volume ? (*fields_.volume)[i] / mean_volume_ : Scalar(1); }

    /// Neighbour search radius (the largest support, with per-particle smoothing lengths).
    Scalar support_radius() const { return Kernel::support_radius(h_); }
    /// The support of the pair i, j: R h_ij with h_ij = (h_i + h_j) / 2, as the Brookshaw
    /// operator's (support_radius() without per-particle lengths). The mean, not h_i: a fine
    /// particle at a change of resolution then reaches as far into the coarse zone as its
    /// coarse neighbours reach towards it, so its fit is not one-sided.
    Scalar pair_support(std::size_t i, std::size_t j) const
    {
        return fields_.smoothing_length ? Kernel::support_radius(fields_.pair_smoothing_length(i, j)) : support_radius();
    }
    /// Whether the supports differ from row to row (per-particle smoothing lengths).
    bool variable_support() const { return fields_.smoothing_length != nullptr; }

    /// \throws invalid_particles when M_i is singular to the pivot tolerance
    template <class Neighbours, class Out>
    void row_weights(std::size_t i, const Neighbours& nb, Out& c) const
    {
        const Scalar h = h_of(i);
        moment_factor m;
        factor(i, nb, m);
        Scalar coef[unknowns];
        solve(m, laplacian_selector(), coef);
        const Scalar inv_h2 = Scalar(1) / (h * h);
        for (std::size_t k = 0; k < nb.size(); ++k) {
            Scalar p[unknowns];
            basis(nb[k], h, p);
            Scalar cp = Scalar(0);
            for (int r = 0; r < unknowns; ++r) cp += coef[r] * p[r];
            c[k] = pair_weight(i, nb[k], h) * cp * inv_h2;
        }
    }

    /// Weights of ∇·(k ∇ψ)_i for the assembly's conductivity_field `k`: with a mean or
    /// interface treatment, k_ij c_ij; with gradient_fit, the weights of k_i ∇²ψ_i + ∇k_i · ∇ψ_i, where
    /// ∇k_i = Σ_j g_ij (k_j − k_i) comes from the same fit (exact for linear k, so the row is
    /// exact for quadratic ψ and linear k); with interface_fit, see interface_row_weights.
    /// Returns the row's known correction: Σ_j c_ij (ψ_j − ψ_i) = f_i + correction (0 but for
    /// interface_fit).
    /// \throws invalid_particles when M_i is singular to the pivot tolerance
    template <class Neighbours, class Conductivity, class Out>
    Scalar conductive_row_weights(std::size_t i, const Neighbours& nb, const Conductivity& k, Out& c) const
    {
        const Scalar h = h_of(i);
        if (prm_.conductivity == conductivity_treatment::interface_fit) return interface_row_weights(i, nb, k, c);
        if (prm_.conductivity != conductivity_treatment::gradient_fit) {
            row_weights(i, nb, c);
            for (std::size_t m = 0; m < nb.size(); ++m) c[m] *= k.pair(prm_.conductivity, i, nb[m]);
            return Scalar(0);
        }
        moment_factor m;
        factor(i, nb, m);
        Scalar coef[unknowns], gcoef[dimension][unknowns];
        solve(m, laplacian_selector(), coef);
        for (int a = 0; a < dimension; ++a) {
            Scalar e[unknowns] = {};
            e[a] = Scalar(1);
            solve(m, e, gcoef[a]);
        }
        // h ∂_a k_i = Σ_j W_ij (g_aᵀ p_ij)(k_j − k_i); the gradient weights are then
        // W_ij Σ_a (∂_a k_i / h)(g_aᵀ p_ij) = W_ij Σ_a (h ∂_a k_i)(g_aᵀ p_ij) / h².
        Scalar hgrad_k[dimension] = {};
        for (std::size_t q = 0; q < nb.size(); ++q) {
            Scalar p[unknowns];
            basis(nb[q], h, p);
            const Scalar w = pair_weight(i, nb[q], h) * (k[nb[q].j] - k[i]);
            for (int a = 0; a < dimension; ++a) {
                Scalar gp = Scalar(0);
                for (int r = 0; r < unknowns; ++r) gp += gcoef[a][r] * p[r];
                hgrad_k[a] += w * gp;
            }
        }
        const Scalar inv_h2 = Scalar(1) / (h * h);
        for (std::size_t q = 0; q < nb.size(); ++q) {
            Scalar p[unknowns];
            basis(nb[q], h, p);
            Scalar cp = Scalar(0), gp = Scalar(0);
            for (int r = 0; r < unknowns; ++r) cp += coef[r] * p[r];
            for (int a = 0; a < dimension; ++a)
                for (int r = 0; r < unknowns; ++r) gp += hgrad_k[a] * gcoef[a][r] * p[r];
            const Scalar w = pair_weight(i, nb[q], h);
            // k_i = 1 and ∇k = 0 give w · cp · inv_h2 bit for bit, as row_weights does.
            c[q] = w * cp * inv_h2 * k[i] + w * gp * inv_h2;
        }
        return Scalar(0);
    }

    /// What neumann_row_weights returns: the row reads Σ_j c_ij (ψ_j − ψ_i) = −(flux g_N + source f_i).
    struct neumann_row {
        Scalar flux = Scalar(0);   ///< factor of g_N = ∂Ψ/∂n
        Scalar source = Scalar(0); ///< factor of f at the wall particle
        /// Known part of the row (interface_fit across a material interface):
        /// Σ_j c_ij (ψ_j − ψ_i) = −(flux g_N + source f_i) + correction.
        Scalar correction = Scalar(0);
    };

    /// The row of a Neumann wall particle: the finite-pointset fit of ψ_i, ∇ψ_i and the Hessian
    /// to the neighbours' values, with n·∇ψ_i = g_N and ∇²ψ_i = f_i as exact constraints
    /// (Lagrange multipliers). ψ_i = Σ_j α_j ψ_j + β_N h g_N + β_f h² f_i with Σ_j α_j = 1 (the
    /// fit reproduces constants), exact for every quadratic, and the row, scaled by 1/h² to the
    /// interior rows' size, has the positive diagonal 1/h² however the neighbours lie.
    /// \param i   the wall particle (for messages)
    /// \param nb  its neighbours, as row_weights takes them
    /// \param n   the outward unit normal at particle i
    /// \param c   the weights c_ij, in the order of nb
    /// \throws invalid_particles when the constrained fit is singular (too few neighbours)
    template <class Neighbours, class Normal, class Out>
    neumann_row neumann_row_weights(std::size_t i, const Neighbours& nb, const Normal& n, Out& c) const
    {
        const Scalar no_gradient[dimension] = {};
        return constrained_wall_row(i, nb, n, Scalar(1), no_gradient, c, same_side);
    }

    /// The row of a Neumann wall particle in a medium of conductivity k: as neumann_row_weights,
    /// with the conductive equation k_i ∇²ψ_i + ∇k_i · ∇ψ_i = f_i as the second constraint, so
    /// that the wall sees the same equation as the interior rows. ∇k_i comes from the
    /// unconstrained fit of k over the neighbours (exact for linear k), except under
    /// interface_series and interface_fit, whose piecewise-constant k has ∇k = 0 inside each
    /// material. The
    /// flux datum is still g_N = ∂Ψ/∂n. k_i = 1 with ∇k = 0 gives neumann_row_weights' row bit
    /// for bit.
    /// \throws invalid_particles when the constrained fit or the fit of k is singular
    template <class Neighbours, class Normal, class Conductivity, class Out>
    neumann_row conductive_neumann_row_weights(std::size_t i, const Neighbours& nb, const Normal& n,
                                               const Conductivity& k, Out& c) const
    {
        const Scalar h = h_of(i);
        Scalar hgrad_k[dimension] = {};
        if (prm_.conductivity != conductivity_treatment::interface_series &&
            prm_.conductivity != conductivity_treatment::interface_fit) {
            moment_factor mf;
            factor(i, nb, mf);
            for (int a = 0; a < dimension; ++a) {
                Scalar e[unknowns] = {}, g[unknowns];
                e[a] = Scalar(1);
                solve(mf, e, g);
                for (std::size_t q = 0; q < nb.size(); ++q) {
                    Scalar p[unknowns];
                    basis(nb[q], h, p);
                    Scalar gp = Scalar(0);
                    for (int r = 0; r < unknowns; ++r) gp += g[r] * p[r];
                    hgrad_k[a] += pair_weight(i, nb[q], h) * gp * (k[nb[q].j] - k[i]);
                }
            }
        }
        if (prm_.conductivity == conductivity_treatment::interface_fit) {
            // neighbours across a material interface take the other side's expansion, as in the
            // interior rows (interface_row_weights)
            auto across = [&](std::size_t q, Scalar* p, Scalar& w) {
                if (k[nb[q].j] == k[i]) return Scalar(0);
                const Scalar ratio = std::max(Scalar(1), k[i] / k[nb[q].j]);
                w /= ratio * ratio;
                return across_basis(i, nb[q], k, p);
            };
            return constrained_wall_row(i, nb, n, k[i], hgrad_k, c, across);
        }
        return constrained_wall_row(i, nb, n, k[i], hgrad_k, c, same_side);
    }

private:
    /// interface_fit: k_i ∇²ψ_i from a fit in which a neighbour j on i's side has the basis p_ij
    /// and one across the interface (k_j ≠ k_i) the value of the other side's expansion at x_j,
    /// written in i's unknowns (h∇ψ_i, h²∂²ψ_i). With x_Γ the crossing on the segment, n the
    /// interface normal towards j, P = I − n nᵀ, S the shape operator P Hφ P / |∇φ|,
    /// G = ∇ψ_i + ∂²ψ_i (x_Γ − x_i), b = x_j − x_Γ and r = k_i / k_j:
    ///   ψ_j − ψ_i = ∇ψ_i·ξ + ½ ξᵀ∂²ψ_i ξ + (r − 1)(n·G)(n·b) + ½ bᵀJb,
    ///   J = (r − 1)(n·G) S + J_n nᵀ + n J_nᵀ + J_nn n nᵀ,  J_n = (r − 1)(P ∂²ψ_i n + S G),
    ///   J_nn = f_j/k_j − f_i/k_i − (r − 1)(n·G) tr S:
    /// the surface Hessian of Ψ and the flux k ∂Ψ/∂n with its tangential derivative continuous,
    /// and ∇²Ψ = f/k on each side (f at the particles: an O(h) error in J_nn costs O(h³) in ψ_j).
    /// J_nn's data term is the row's correction: Σ_j c_ij (ψ_j − ψ_i) = f_i + correction.
    template <class Neighbours, class Conductivity, class Out>
    Scalar interface_row_weights(std::size_t i, const Neighbours& nb, const Conductivity& k, Out& c) const
    {
        const Scalar h = h_of(i);
        if (!k.has_level_set || k.source == nullptr)
            throw invalid_parameter("least_squares_laplacian: conductivity = interface-fit needs the interface as the "
                                    "scene's material_level_set(x), which this scene does not give");
        std::vector<std::array<Scalar, unknowns>> q(nb.size());
        std::vector<Scalar> weight(nb.size()), known(nb.size(), Scalar(0));
        bool across = false;
        for (std::size_t m = 0; m < nb.size(); ++m) {
            basis(nb[m], h, q[m].data());
            weight[m] = pair_weight(i, nb[m], h);
            if (k[nb[m].j] != k[i]) {
                across = true;
                known[m] = across_basis(i, nb[m], k, q[m].data());
                // Seen from the better conductor, a neighbour across varies k_i / k_j times as fast
                // with i's gradient: its equation is scaled back to the others' size (the fit stays
                // exact for any positive weights).
                const Scalar ratio = std::max(Scalar(1), k[i] / k[nb[m].j]);
                weight[m] /= ratio * ratio;
            }
        }
        if (!across) { // no interface within the support: the row of a constant k_i
            row_weights(i, nb, c);
            for (std::size_t m = 0; m < nb.size(); ++m) c[m] *= k[i];
            return Scalar(0);
        }
        moment_factor mf;
        auto& mat = mf.l;
        for (std::size_t m = 0; m < nb.size(); ++m)
            for (int r = 0; r < unknowns; ++r)
                for (int t = 0; t <= r; ++t) mat[r][t] += weight[m] * q[m][r] * q[m][t];
        cholesky(i, nb.size(), mf);
        Scalar coef[unknowns];
        solve(mf, laplacian_selector(), coef);
        const Scalar scale = k[i] / (h * h);
        Scalar correction = Scalar(0);
        for (std::size_t m = 0; m < nb.size(); ++m) {
            Scalar cq = Scalar(0);
            for (int r = 0; r < unknowns; ++r) cq += coef[r] * q[m][r];
            c[m] = weight[m] * cq * scale;
            correction += c[m] * known[m];
        }
        return correction;
    }

    /// The basis row of neighbour q across the interface (interface_row_weights); returns the
    /// known part of ψ_j − ψ_i, ½ (f_j/k_j − f_i/k_i)(n·b)².
    template <class Neighbour, class Conductivity>
    Scalar across_basis(std::size_t i, const Neighbour& q, const Conductivity& k, Scalar* out) const
    {
        const Scalar h = h_of(i);
        constexpr int d = dimension;
        using point = std::array<Scalar, static_cast<std::size_t>(d)>;
        const point xi = k.points.point(i);
        const Scalar t_star = k.crossing(i, q);
        point xg{}, a{}, b{}, xi_j{};
        for (int e = 0; e < d; ++e) {
            const Scalar off = q.offset(e); // x_i − x_j
            xg[e] = xi[e] - t_star * off;
            a[e] = xg[e] - xi[e];
            xi_j[e] = -off;
            b[e] = xi_j[e] - a[e];
        }
        // φ oriented negative on i's side; its gradient and Hessian at x_Γ by central differences
        const Scalar sign = k.level_set(xi) < Scalar(0) ? Scalar(1) : Scalar(-1);
        auto phi = [&](point x) { return sign * static_cast<Scalar>(k.level_set(x)); };
        const Scalar delta = Scalar(1e-3) * h;
        Scalar grad[d], hess[d][d];
        const Scalar centre = phi(xg);
        for (int e = 0; e < d; ++e) {
            point p = xg, m = xg;
            p[e] += delta;
            m[e] -= delta;
            const Scalar fp = phi(p), fm = phi(m);
            grad[e] = (fp - fm) / (Scalar(2) * delta);
            hess[e][e] = (fp - Scalar(2) * centre + fm) / (delta * delta);
            for (int f = 0; f < e; ++f) {
                point pp = xg, pm = xg, mp = xg, mm = xg;
                pp[e] += delta, pp[f] += delta;
                pm[e] += delta, pm[f] -= delta;
                mp[e] -= delta, mp[f] += delta;
                mm[e] -= delta, mm[f] -= delta;
                hess[e][f] = hess[f][e] = (phi(pp) - phi(pm) - phi(mp) + phi(mm)) / (Scalar(4) * delta * delta);
            }
        }
        Scalar len2 = Scalar(0);
        for (int e = 0; e < d; ++e) len2 += grad[e] * grad[e];
        if (!(len2 > Scalar(0)) || !math::isfinite(len2))
            throw invalid_particles("least_squares_laplacian: the material level set has no gradient at the interface "
                                    "crossing of particle " + std::to_string(i) + " and neighbour " +
                                    std::to_string(q.j) + ", expected a level set with |grad phi| > 0 where k jumps");
        const Scalar len = math::sqrt(len2);
        Scalar n[d], proj[d][d], shape[d][d], trace_s = Scalar(0);
        for (int e = 0; e < d; ++e) n[e] = grad[e] / len;
        for (int e = 0; e < d; ++e)
            for (int f = 0; f < d; ++f) proj[e][f] = (e == f ? Scalar(1) : Scalar(0)) - n[e] * n[f];
        for (int e = 0; e < d; ++e)
            for (int f = 0; f < d; ++f) {
                Scalar v = Scalar(0);
                for (int g = 0; g < d; ++g)
                    for (int hh = 0; hh < d; ++hh) v += proj[e][g] * hess[g][hh] * proj[hh][f];
                shape[e][f] = v / len;
            }
        for (int e = 0; e < d; ++e) trace_s += shape[e][e];
        const Scalar ratio = k[i] / k[q.j];
        Scalar nb_dot = Scalar(0), bsb = Scalar(0);
        for (int e = 0; e < d; ++e) nb_dot += n[e] * b[e];
        for (int e = 0; e < d; ++e)
            for (int f = 0; f < d; ++f) bsb += b[e] * shape[e][f] * b[f];
        // the value for each unit unknown: the model is linear in them
        for (int r = 0; r < unknowns; ++r) {
            Scalar g[d] = {}, hs[d][d] = {};
            if (r < d) g[r] = Scalar(1) / h;
            else {
                int pos = d;
                for (int e = 0; e < d; ++e)
                    for (int f = e; f < d; ++f, ++pos)
                        if (pos == r) hs[e][f] = hs[f][e] = Scalar(1) / (h * h);
            }
            Scalar big_g[d], hn[d], value = Scalar(0);
            for (int e = 0; e < d; ++e) {
                big_g[e] = g[e];
                hn[e] = Scalar(0);
                for (int f = 0; f < d; ++f) {
                    big_g[e] += hs[e][f] * a[f];
                    hn[e] += hs[e][f] * n[f];
                }
            }
            for (int e = 0; e < d; ++e) {
                value += g[e] * xi_j[e];
                for (int f = 0; f < d; ++f) value += Scalar(0.5) * xi_j[e] * hs[e][f] * xi_j[f];
            }
            Scalar g_n = Scalar(0);
            for (int e = 0; e < d; ++e) g_n += n[e] * big_g[e];
            Scalar jn_b = Scalar(0); // J_n · b, J_n = (r − 1)(P H n + S G)
            for (int e = 0; e < d; ++e) {
                Scalar jn = Scalar(0);
                for (int f = 0; f < d; ++f) jn += proj[e][f] * hn[f] + shape[e][f] * big_g[f];
                jn_b += (ratio - Scalar(1)) * jn * b[e];
            }
            value += (ratio - Scalar(1)) * g_n * nb_dot;
            value += Scalar(0.5) * (ratio - Scalar(1)) * g_n * (bsb - trace_s * nb_dot * nb_dot) + nb_dot * jn_b;
            out[r] = value;
        }
        const Scalar jump = (*k.source)[q.j] / k[q.j] - (*k.source)[i] / k[i];
        return Scalar(0.5) * jump * nb_dot * nb_dot;
    }

    /// Every neighbour on the wall particle's side: its plain basis (constrained_wall_row).
    static constexpr auto same_side = [](std::size_t, Scalar*, Scalar&) { return Scalar(0); };

    /// The constrained fit of a wall particle: n·∇ψ_i = g_N and, divided by k_i,
    /// ∇²ψ_i + (∇k_i / k_i)·∇ψ_i = f_i / k_i, with h∇k_i given as hgrad_k. `model(q, p, w)` may
    /// replace neighbour q's basis p (after its 1) and weight w and returns the known part of its
    /// ψ_j − ψ_i (a neighbour across a material interface).
    template <class Neighbours, class Normal, class Out, class Model>
    neumann_row constrained_wall_row(std::size_t i, const Neighbours& nb, const Normal& n, Scalar k_i,
                                     const Scalar* hgrad_k, Out& c, Model model) const
    {
        const Scalar h = h_of(i);
        constexpr int m = unknowns + 1, size = m + 2; // (ψ_i, fit) and two multipliers
        Scalar k[size][size + 1] = {};                // [K | e_0]
        // Weights W_ij / W(0): the fit's block and the constraints' unit entries of one size at
        // any h, so that the pivot test does not depend on the spacing (α does not change).
        const Scalar w0 = Kernel::w(Scalar(0), h);
        std::vector<Scalar> known(nb.size()), weight(nb.size());
        std::vector<std::array<Scalar, m>> rows(nb.size());
        for (std::size_t q = 0; q < nb.size(); ++q) {
            Scalar* p = rows[q].data();
            p[0] = Scalar(1);
            basis(nb[q], h, p + 1);
            weight[q] = pair_weight(i, nb[q], h) / w0;
            known[q] = model(q, p + 1, weight[q]);
            for (int r = 0; r < m; ++r)
                for (int t = 0; t < m; ++t) k[r][t] += weight[q] * p[r] * p[t];
        }
        for (int a = 0; a < dimension; ++a) { // n · (h ∇ψ) and Σ h² ∂_aa ψ + Σ (h ∂_a k / k) (h ∂_a ψ)
            k[m][1 + a] = k[1 + a][m] = static_cast<Scalar>(n[static_cast<std::size_t>(a)]);
            k[m + 1][1 + square_position(a)] = k[1 + square_position(a)][m + 1] = Scalar(1);
            k[m + 1][1 + a] = k[1 + a][m + 1] = hgrad_k[a] / k_i;
        }
        k[0][size] = Scalar(1);
        // K is symmetric indefinite: Gaussian elimination with partial pivoting on K z = e_0.
        Scalar largest = Scalar(0);
        for (int r = 0; r < m; ++r) largest = std::max(largest, math::abs(k[r][r]));
        for (int col = 0; col < size; ++col) {
            int piv = col;
            for (int r = col + 1; r < size; ++r)
                if (math::abs(k[r][col]) > math::abs(k[piv][col])) piv = r;
            if (!(math::abs(k[piv][col]) > static_cast<Scalar>(prm_.pivot_tolerance) * largest))
                throw invalid_particles("least_squares_laplacian: the constrained fit of Neumann particle " +
                                        std::to_string(i) + " is singular (pivot " + std::to_string(col) + " with " +
                                        std::to_string(nb.size()) + " neighbours): too few neighbours for a "
                                        "second-order wall fit");
            if (piv != col)
                for (int t = 0; t <= size; ++t) std::swap(k[piv][t], k[col][t]);
            for (int r = col + 1; r < size; ++r) {
                const Scalar f = k[r][col] / k[col][col];
                for (int t = col; t <= size; ++t) k[r][t] -= f * k[col][t];
            }
        }
        Scalar z[size];
        for (int r = size - 1; r >= 0; --r) {
            Scalar v = k[r][size];
            for (int t = r + 1; t < size; ++t) v -= k[r][t] * z[t];
            z[r] = v / k[r][r];
        }
        // α_j = W_ij (1, p_ij) · z[0 .. m), β_N = z[m], β_f = z[m + 1] (K symmetric: zᵀ = e_0ᵀ K⁻¹).
        const Scalar inv_h2 = Scalar(1) / (h * h);
        Scalar correction = Scalar(0);
        for (std::size_t q = 0; q < nb.size(); ++q) {
            const Scalar* p = rows[q].data();
            Scalar alpha = Scalar(0);
            for (int r = 0; r < m; ++r) alpha += z[r] * p[r];
            c[q] = weight[q] * alpha * inv_h2;
            correction += c[q] * known[q];
        }
        // (Σ α_j (ψ_j − known_j) − ψ_i)/h² = −(β_N g_N / h + β_f f / k_i)
        return {z[m] / h, z[m + 1] / k_i, correction};
    }

    /// The Cholesky factor of M_i in its lower triangle.
    struct moment_factor {
        Scalar l[unknowns][unknowns] = {};
    };

    /// e with 1 at the squares' positions: the fit's ∇² (times h²).
    static const Scalar* laplacian_selector()
    {
        static const auto e = [] {
            std::array<Scalar, unknowns> v{};
            for (int a = 0; a < dimension; ++a) v[square_position(a)] = Scalar(1);
            return v;
        }();
        return e.data();
    }

    /// M_i = Σ_j W_ij p_ij p_ijᵀ, factored M = L Lᵀ in place.
    /// \throws invalid_particles when a pivot falls below the tolerance
    template <class Neighbours>
    void factor(std::size_t i, const Neighbours& nb, moment_factor& f) const
    {
        const Scalar h = h_of(i);
        auto& m = f.l;
        for (std::size_t k = 0; k < nb.size(); ++k) {
            Scalar p[unknowns];
            basis(nb[k], h, p);
            const Scalar w = pair_weight(i, nb[k], h);
            for (int r = 0; r < unknowns; ++r)
                for (int s = 0; s <= r; ++s) m[r][s] += w * p[r] * p[s];
        }
        cholesky(i, nb.size(), f);
    }

    /// M = L Lᵀ in place (M in the lower triangle of f.l).
    /// \throws invalid_particles when a pivot falls below the tolerance
    void cholesky(std::size_t i, std::size_t neighbours, moment_factor& f) const
    {
        auto& m = f.l;
        Scalar largest = Scalar(0);
        for (int r = 0; r < unknowns; ++r) largest = std::max(largest, m[r][r]);
        for (int r = 0; r < unknowns; ++r) {
            for (int s = 0; s < r; ++s) {
                Scalar v = m[r][s];
                for (int t = 0; t < s; ++t) v -= m[r][t] * m[s][t];
                m[r][s] = v / m[s][s];
            }
            Scalar d = m[r][r];
            for (int t = 0; t < r; ++t) d -= m[r][t] * m[r][t];
            if (!(d > static_cast<Scalar>(prm_.pivot_tolerance) * largest))
                throw invalid_particles("least_squares_laplacian: moment matrix of particle " + std::to_string(i) +
                                        " is singular (pivot " + std::to_string(r) + " = " + to_text(d) + " with " +
                                        std::to_string(neighbours) + " neighbours): too few or " +
                                        (dimension == 2 ? "collinear" : "coplanar") +
                                        " neighbours for a second-order fit");
            m[r][r] = math::sqrt(d);
        }
    }

    /// x = M⁻¹ e from the factor: L y = e, Lᵀ x = y.
    static void solve(const moment_factor& f, const Scalar* e, Scalar* x)
    {
        const auto& m = f.l;
        Scalar y[unknowns];
        for (int r = 0; r < unknowns; ++r) {
            y[r] = e[r];
            for (int t = 0; t < r; ++t) y[r] -= m[r][t] * y[t];
            y[r] /= m[r][r];
        }
        for (int r = unknowns - 1; r >= 0; --r) {
            Scalar v = y[r];
            for (int t = r + 1; t < unknowns; ++t) v -= m[t][r] * x[t];
            x[r] = v / m[r][r];
        }
    }

    /// Position of ξ_a²/2 in the basis: the second-order terms follow the first-order ones as
    /// the upper triangle of the Hessian, row by row.
    static constexpr int square_position(int a)
    {
        int pos = dimension;
        for (int r = 0; r < a; ++r) pos += dimension - r;
        return pos;
    }

    /// p_ij of one neighbour (2D: ξ, η, ξ²/2, ξη, η²/2).
    template <class Neighbour>
    void basis(const Neighbour& q, Scalar h, Scalar* p) const
    {
        Scalar xi[dimension];
        for (int a = 0; a < dimension; ++a) xi[a] = -q.offset(a) / h; // x_j − x_i, scaled
        int pos = 0;
        for (int a = 0; a < dimension; ++a) p[pos++] = xi[a];
        for (int a = 0; a < dimension; ++a)
            for (int b = a; b < dimension; ++b) p[pos++] = a == b ? xi[a] * xi[a] / Scalar(2) : xi[a] * xi[b];
    }

    /// The smoothing length of row i (its basis is scaled by it).
    Scalar h_of(std::size_t i) const { return fields_.smoothing_length ? (*fields_.smoothing_length)[i] : h_; }
    /// The fit's weight of neighbour q in row i: W(r / h, h), with per-particle lengths at the
    /// pair's h_ij.
    template <class Neighbour>
    Scalar pair_weight(std::size_t i, const Neighbour& q, Scalar h) const
    {
        if (!fields_.smoothing_length) return Kernel::w(q.r / h, h);
        const Scalar hp = fields_.pair_smoothing_length(i, q.j);
        return Kernel::w(q.r / hp, hp);
    }

    params prm_{};
    Scalar h_ = Scalar(0);           // κ Δx, or the largest h_i
    Scalar mean_volume_ = Scalar(1); // V̄ of row_scale
    particle_fields<Scalar> fields_{}; // the smoothing lengths h_i and volumes V_i, or none
};

} // namespace sphaml::sph
