#pragma once
/// \file
/// How an operator in difference form carries a conductivity k(x) > 0, so that it
/// approximates ∇·(k ∇ψ) instead of ∇²ψ.

#include <cstddef>
#include <string>
#include <vector>

#include "../core/error.hpp"

namespace sphaml::sph {

/// The treatment of a conductivity in a Laplacian's weights c_ij.
enum class conductivity_treatment {
    /// c_ij · 2 k_i k_j / (k_i + k_j): the Cleary–Monaghan form (J. Comput. Phys. 148, 1999).
    /// Symmetric when c_ij is, and flux-continuous across a jump: the pair's flux goes
    /// through the harmonic mean, as through two resistances in series.
    harmonic_mean,
    /// c_ij · (k_i + k_j) / 2: consistent for smooth k, but across a jump the side with the
    /// larger k dominates every pair, which smears the interface (kept for comparison).
    arithmetic_mean,
    /// k_i ∇²ψ + ∇k_i · ∇ψ with ∇k_i and ∇ψ from the same least-squares fit: second order
    /// for smooth k on any layout (least-squares operator only; not conservative, so not for jumps).
    gradient_fit,
    /// For a piecewise-constant k (materials): the series conductivity of the segment from
    /// x_i to x_j, 1/k_ij = t*/k_i + (1 − t*)/k_j, with the interface t* located on the segment
    /// by bisection of k; a pair inside one material (k_i = k_j) takes k_i. Exact for a
    /// flux-continuous piecewise-linear Ψ across a planar interface, so it keeps the
    /// least-squares operator's order where the node means lose it; at most one interface
    /// per pair, and not for a smooth k (which it would read as a jump at x_i).
    interface_series,
    /// For a piecewise-constant k with the interface given as the scene's level set
    /// (material_level_set, φ = 0 on the interface): least squares only, a fit in which the
    /// neighbours across the interface are modelled by the other material's Taylor expansion,
    /// tied to this particle's by the jump conditions [Ψ] = 0 and [k ∂Ψ/∂n] = 0 and their
    /// tangential derivatives (with the interface's curvature), the jump of ∂²Ψ/∂n² a free
    /// unknown of the fit. Exact for piecewise quadratics across a planar interface, second
    /// order across curved ones, for fields that vary along the interface too.
    interface_fit,
};

/// "harmonic", "arithmetic", "fit", "interface" or "interface-fit", as the tools name them.
inline const char* to_string(conductivity_treatment t)
{
    switch (t) {
    case conductivity_treatment::harmonic_mean: return "harmonic";
    case conductivity_treatment::arithmetic_mean: return "arithmetic";
    case conductivity_treatment::gradient_fit: return "fit";
    case conductivity_treatment::interface_series: return "interface";
    case conductivity_treatment::interface_fit: return "interface-fit";
    }
    return "unknown";
}

/// The treatment named "harmonic", "arithmetic", "fit", "interface" or "interface-fit".
/// \throws invalid_parameter for any other name
inline conductivity_treatment parse_conductivity_treatment(const std::string& name)
{
    if (name == "harmonic") return conductivity_treatment::harmonic_mean;
    if (name == "arithmetic") return conductivity_treatment::arithmetic_mean;
    if (name == "fit") return conductivity_treatment::gradient_fit;
    if (name == "interface") return conductivity_treatment::interface_series;
    if (name == "interface-fit") return conductivity_treatment::interface_fit;
    throw invalid_parameter("conductivity treatment = '" + name +
                            "', expected harmonic, arithmetic, fit, interface or interface-fit");
}

/// No level set: the conductivity_field of a scene without material_level_set.
struct no_level_set {
    /// Never called (has_level_set is false).
    template <class Point>
    double operator()(const Point&) const
    {
        return 0.0;
    }
};

/// The conductivity a Laplacian's conductive_row_weights sees: k at every particle, and the
/// pair conductivity k_ij of a treatment, which for interface_series evaluates k along the
/// segment (through `at`, the scene's k at a point).
template <class Scalar, class Points, class PointConductivity, class LevelSet = no_level_set>
struct conductivity_field {
    const std::vector<Scalar>& k;  ///< k at every particle
    const Points& points;          ///< the particles: points.point(i) is x_i
    PointConductivity at;          ///< k at a point (an array of coordinates)
    LevelSet level_set;            ///< φ at a point: the scene's material_level_set
    bool has_level_set = false;    ///< whether level_set is the scene's
    /// f at every particle, for a treatment that needs it (interface_fit); null otherwise.
    const std::vector<Scalar>* source = nullptr;
    /// Bisection steps of interface_series: t* to 2⁻⁴⁰ of the pair distance.
    static constexpr int bisection_steps = 40;

    /// k_i.
    Scalar operator[](std::size_t i) const { return k[i]; }

    /// k_ij of particle i and its neighbour q (q.j, and q.offset(a) = x_i − x_j).
    template <class Neighbour>
    Scalar pair(conductivity_treatment t, std::size_t i, const Neighbour& q) const
    {
        const Scalar ki = k[i], kj = k[q.j];
        switch (t) {
        case conductivity_treatment::arithmetic_mean: return (ki + kj) / Scalar(2);
        case conductivity_treatment::interface_series: {
            if (ki == kj) return ki;
            const Scalar t_star = crossing(i, q);
            return Scalar(1) / (t_star / ki + (Scalar(1) - t_star) / kj);
        }
        default: return Scalar(2) * ki * kj / (ki + kj);
        }
    }

    /// Where the segment from x_i to its neighbour x_j leaves k_i: t* in x_i + t* (x_j − x_i),
    /// by bisection of k (k_i ≠ k_j).
    template <class Neighbour>
    Scalar crossing(std::size_t i, const Neighbour& q) const
    {
        const Scalar ki = k[i];
        const auto xi = points.point(i);
        Scalar lo = Scalar(0), hi = Scalar(1); // k(x(lo)) = k_i, k(x(hi)) ≠ k_i
        for (int s = 0; s < bisection_steps; ++s) {
            const Scalar mid = (lo + hi) / Scalar(2);
            auto x = xi;
            for (std::size_t a = 0; a < x.size(); ++a) x[a] -= mid * q.offset(static_cast<int>(a));
            (at(x) == ki ? lo : hi) = mid;
        }
        return (lo + hi) / Scalar(2);
    }
};

} // namespace sphaml::sph
