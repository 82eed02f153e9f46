#pragma once
/// \file
/// Forward-mode automatic differentiation to second order: a value with its gradient and
/// Hessian in N variables, carried through arithmetic and the elementary functions by the chain
/// rule. A field written once as a template callable gives its value, ∇ and ∇² without a
/// derivative derived by hand (the manufactured solutions of scene/manufactured_solution.hpp).

#include <array>
#include <cmath>
#include <cstddef>

namespace sphaml::math {

/// v, ∂v/∂x_a and ∂²v/∂x_a∂x_b of a function of N variables at one point.
/// \code
///   auto psi = [](const auto& x) { using std::sin; return sin(x[0]) * x[1] * x[1]; };
///   std::array<second_order_dual<double, 2>, 2> x{variable<2>(0.3, 0), variable<2>(0.7, 1)};
///   auto p = psi(x); // p.value, p.gradient[a], p.hessian[a][b]
/// \endcode
template <class Scalar, int N>
struct second_order_dual {
    Scalar value = Scalar(0);                           ///< v
    std::array<Scalar, N> gradient{};                   ///< ∂v/∂x_a
    std::array<std::array<Scalar, N>, N> hessian{};     ///< ∂²v/∂x_a∂x_b

    second_order_dual() = default;
    /// A constant (its derivatives are zero); implicit, so that constants mix with variables.
    second_order_dual(Scalar c) : value(c) {} // NOLINT(google-explicit-constructor)

    /// The Laplacian Σ_a ∂²v/∂x_a².
    Scalar laplacian() const
    {
        Scalar sum = Scalar(0);
        for (int a = 0; a < N; ++a) sum += hessian[a][a];
        return sum;
    }

    /// Compound assignment by the operators below.
    ///@{
    second_order_dual& operator+=(const second_order_dual& o) { return *this = *this + o; }
    second_order_dual& operator-=(const second_order_dual& o) { return *this = *this - o; }
    second_order_dual& operator*=(const second_order_dual& o) { return *this = *this * o; }
    second_order_dual& operator/=(const second_order_dual& o) { return *this = *this / o; }
    ///@}

    /// The chain rule for g(u): g(v), g'(v) ∇v, g'(v) ∇²v + g''(v) ∇v ∇vᵀ.
    second_order_dual chain(Scalar g, Scalar g1, Scalar g2) const
    {
        second_order_dual r;
        r.value = g;
        for (int a = 0; a < N; ++a) {
            r.gradient[a] = g1 * gradient[a];
            for (int b = 0; b < N; ++b) r.hessian[a][b] = g1 * hessian[a][b] + g2 * gradient[a] * gradient[b];
        }
        return r;
    }

    /// u + v.
    friend second_order_dual operator+(const second_order_dual& u, const second_order_dual& v)
    {
        second_order_dual r;
        r.value = u.value + v.value;
        for (int a = 0; a < N; ++a) {
            r.gradient[a] = u.gradient[a] + v.gradient[a];
            for (int b = 0; b < N; ++b) r.hessian[a][b] = u.hessian[a][b] + v.hessian[a][b];
        }
        return r;
    }
    /// −u.
    friend second_order_dual operator-(const second_order_dual& u) { return u.chain(-u.value, Scalar(-1), Scalar(0)); }
    /// +u.
    friend second_order_dual operator+(const second_order_dual& u) { return u; }
    /// u − v.
    friend second_order_dual operator-(const second_order_dual& u, const second_order_dual& v) { return u + (-v); }
    /// u v, by the product rule.
    friend second_order_dual operator*(const second_order_dual& u, const second_order_dual& v)
    {
        second_order_dual r;
        r.value = u.value * v.value;
        for (int a = 0; a < N; ++a) {
            r.gradient[a] = u.gradient[a] * v.value + u.value * v.gradient[a];
            for (int b = 0; b < N; ++b)
                r.hessian[a][b] = u.hessian[a][b] * v.value + u.gradient[a] * v.gradient[b] +
                                  u.gradient[b] * v.gradient[a] + u.value * v.hessian[a][b];
        }
        return r;
    }
    /// u / v, as u times 1/v by the chain rule.
    friend second_order_dual operator/(const second_order_dual& u, const second_order_dual& v)
    {
        const Scalar inv = Scalar(1) / v.value;
        return u * v.chain(inv, -inv * inv, Scalar(2) * inv * inv * inv);
    }

    /// Comparisons of the values (a piecewise field branches on them).
    ///@{
    friend bool operator<(const second_order_dual& u, const second_order_dual& v) { return u.value < v.value; }
    friend bool operator>(const second_order_dual& u, const second_order_dual& v) { return u.value > v.value; }
    friend bool operator<=(const second_order_dual& u, const second_order_dual& v) { return u.value <= v.value; }
    friend bool operator>=(const second_order_dual& u, const second_order_dual& v) { return u.value >= v.value; }
    ///@}
};

/// The variable x_a at value v: gradient e_a, Hessian 0.
template <int N, class Scalar>
second_order_dual<Scalar, N> variable(Scalar v, int a)
{
    second_order_dual<Scalar, N> r(v);
    r.gradient[static_cast<std::size_t>(a)] = Scalar(1);
    return r;
}

// The elementary functions, found by argument-dependent lookup from a callable that says
// `using std::sin;` (and so on) and calls sin(x) unqualified.

/// sin(u)
template <class S, int N>
second_order_dual<S, N> sin(const second_order_dual<S, N>& u)
{
    using std::sin, std::cos;
    return u.chain(sin(u.value), cos(u.value), -sin(u.value));
}
/// cos(u)
template <class S, int N>
second_order_dual<S, N> cos(const second_order_dual<S, N>& u)
{
    using std::sin, std::cos;
    return u.chain(cos(u.value), -sin(u.value), -cos(u.value));
}
/// exp(u)
template <class S, int N>
second_order_dual<S, N> exp(const second_order_dual<S, N>& u)
{
    using std::exp;
    const S e = exp(u.value);
    return u.chain(e, e, e);
}
/// log(u), u > 0
template <class S, int N>
second_order_dual<S, N> log(const second_order_dual<S, N>& u)
{
    using std::log;
    return u.chain(log(u.value), S(1) / u.value, -S(1) / (u.value * u.value));
}
/// sqrt(u), u > 0
template <class S, int N>
second_order_dual<S, N> sqrt(const second_order_dual<S, N>& u)
{
    using std::sqrt;
    const S s = sqrt(u.value);
    return u.chain(s, S(0.5) / s, -S(0.25) / (s * u.value));
}
/// tanh(u)
template <class S, int N>
second_order_dual<S, N> tanh(const second_order_dual<S, N>& u)
{
    using std::tanh;
    const S t = tanh(u.value), d = S(1) - t * t;
    return u.chain(t, d, S(-2) * t * d);
}
/// atan(u)
template <class S, int N>
second_order_dual<S, N> atan(const second_order_dual<S, N>& u)
{
    using std::atan;
    const S d = S(1) / (S(1) + u.value * u.value);
    return u.chain(atan(u.value), d, S(-2) * u.value * d * d);
}
/// u^p for a real exponent (u > 0 unless p is a whole number)
template <class S, int N>
second_order_dual<S, N> pow(const second_order_dual<S, N>& u, S p)
{
    using std::pow;
    return u.chain(pow(u.value, p), p * pow(u.value, p - S(1)), p * (p - S(1)) * pow(u.value, p - S(2)));
}

} // namespace sphaml::math
