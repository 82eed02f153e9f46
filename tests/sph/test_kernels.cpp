// Kernel properties: unit integral by quadrature, dW/dq against finite differences,
// W = 0 on and outside the support, in 1, 2 and 3 dimensions.

#include <catch2/catch.hpp>

#include <cmath>

#include <sphaml/sph/cubic_spline.hpp>
#include <sphaml/sph/quintic_spline.hpp>
#include <sphaml/sph/wendland_c2.hpp>

namespace {

/// ∫ W dV over R^d for a radial kernel by composite Simpson in r (the kernels are
/// piecewise polynomials with breaks at integer q, so nodes on the breaks make it exact to round-off).
template <class K>
double integral(double h)
{
    const double R = K::support_radius(h);
    const int n = 3000; // even, a multiple of the support factor
    const double dr = R / n;
    auto shell = [&](double r) {
        const double w = K::w(r / h, h);
        if constexpr (K::dimension == 1) return 2.0 * w;
        else if constexpr (K::dimension == 2) return 2.0 * M_PI * r * w;
        else return 4.0 * M_PI * r * r * w;
    };
    double s = shell(0.0) + shell(R);
    for (int i = 1; i < n; ++i) s += (i % 2 ? 4.0 : 2.0) * shell(i * dr);
    return s * dr / 3.0;
}

} // namespace

TEMPLATE_TEST_CASE("kernel integrates to one", "[kernel]",
                   (sphaml::sph::quintic_spline<double, 1>), (sphaml::sph::quintic_spline<double, 2>), (sphaml::sph::quintic_spline<double, 3>),
                   (sphaml::sph::wendland_c2<double, 1>), (sphaml::sph::wendland_c2<double, 2>), (sphaml::sph::wendland_c2<double, 3>),
                   (sphaml::sph::cubic_spline<double, 1>), (sphaml::sph::cubic_spline<double, 2>), (sphaml::sph::cubic_spline<double, 3>))
{
    for (double h : {0.01, 0.5, 2.0}) CHECK(integral<TestType>(h) == Approx(1.0).epsilon(1e-10));
}

TEMPLATE_TEST_CASE("kernel derivative matches central differences", "[kernel]",
                   (sphaml::sph::quintic_spline<double, 2>), (sphaml::sph::wendland_c2<double, 2>), (sphaml::sph::cubic_spline<double, 2>),
                   (sphaml::sph::wendland_c2<double, 1>), (sphaml::sph::quintic_spline<double, 3>))
{
    const double h = 0.3, d = 1e-6;
    const double qmax = TestType::support_factor();
    for (double q = 0.05; q < qmax - 0.01; q += 0.0731) {
        const double fd = (TestType::w(q + d, h) - TestType::w(q - d, h)) / (2 * d);
        const double scale = TestType::normalisation(h);
        CHECK(TestType::dw_dq(q, h) == Approx(fd).margin(1e-7 * scale));
    }
}

TEMPLATE_TEST_CASE("kernel vanishes on and beyond its support, is positive and decreasing inside", "[kernel]",
                   (sphaml::sph::quintic_spline<double, 2>), (sphaml::sph::wendland_c2<double, 2>), (sphaml::sph::cubic_spline<double, 2>))
{
    const double h = 0.7, qmax = TestType::support_factor();
    CHECK(TestType::support_radius(h) == Approx(qmax * h));
    for (double q : {qmax, qmax + 1e-12, qmax + 0.5, 10.0}) {
        CHECK(TestType::w(q, h) == 0.0);
        CHECK(TestType::dw_dq(q, h) == 0.0);
    }
    double prev = TestType::w(0.0, h);
    for (double q = 0.01; q < qmax; q += 0.01) {
        const double w = TestType::w(q, h);
        CHECK(w > 0.0);
        CHECK(w < prev);
        CHECK(TestType::dw_dq(q, h) < 0.0);
        prev = w;
    }
}

TEST_CASE("quintic spline normalisation is Morris' 7/(478 pi h^2) in 2D", "[kernel]")
{
    const double h = 0.25;
    // W(0) = sigma (3^5 - 6*2^5 + 15) = 66 sigma
    CHECK(sphaml::sph::quintic_spline<double, 2>::w(0.0, h) == Approx(66.0 * 7.0 / (478.0 * M_PI * h * h)).epsilon(1e-15));
}
