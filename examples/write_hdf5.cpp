// Tutorial 4: results in HDF5, opened in ParaView through an XDMF sidecar. Writes
// results.h5 (particles x, y, the field psi, the exact field and the error) and
// results.xdmf beside it; `paraview results.xdmf` shows the particles coloured by any field.
// Links sphaml::io (HDF5). The program reads psi back and checks it.

#include <cmath>
#include <cstdio>
#include <string>

#include <sphaml/io/hdf5_file.hpp>
#include <sphaml/io/xdmf.hpp>
#include <sphaml/sphaml.hpp>

int main(int argc, char** argv)
{
    using namespace sphaml;
    const std::string stem = argc > 1 ? argv[1] : "results";
    auto particles = sph::make_uniform_lattice<double>(64);
    sph::apply_canonical_disorder(particles, {0.499999, /*seed=*/2});
    const scene::c1_polynomial<double> c1;
    const auto sys = sph::assemble_poisson(particles, c1, sph::least_squares_laplacian<>{});
    std::vector<double> psi;
    if (!solve(sys, psi).converged()) return 1;

    // One value per particle: ψ at free particles, the Dirichlet value at wall particles.
    const std::vector<double> field = sys.full_field(psi);
    std::vector<double> exact(particles.size()), error(particles.size());
    for (std::size_t p = 0; p < particles.size(); ++p) {
        exact[p] = scene::exact_at(c1, particles.point(p));
        error[p] = field[p] - exact[p];
    }
    {
        io::file f(stem + ".h5", io::file::mode::create);
        const auto g = f.root().create_group("c1");
        g.write("x", particles.x());
        g.write("y", particles.y());
        g.write("psi", field);
        g.write("exact", exact);
        g.write("error", error);
        g.attribute("np", 64);
        f.close();
    }
    io::write_xdmf(stem + ".xdmf", stem + ".h5",
                   {{"C1, eta = 0.499999", "/c1", static_cast<std::int64_t>(particles.size()), {"psi", "exact", "error"}, "", 2}});

    const io::file back(stem + ".h5", io::file::mode::read);
    const auto read = back.root().open_group("c1").read<double>("psi");
    double worst = 0.0;
    for (double e : error) worst = std::max(worst, std::abs(e));
    std::printf("wrote %s.h5 and %s.xdmf: %zu particles, L-inf error %.2e\n", stem.c_str(), stem.c_str(),
                particles.size(), worst);
    return read == field && worst < 1e-4 ? 0 : 1;
}
