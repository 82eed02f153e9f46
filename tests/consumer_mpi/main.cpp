// A downstream project: find_package(sphaml COMPONENTS mpi), each rank assembles its slab of
// C2-3D and hypre's PCG + BoomerAMG solves the distributed system.
#include <mpi.h>

#include <HYPRE_utilities.h>

#include <cstdio>

#include <sphaml/mpi/boomeramg_solver.hpp>
#include <sphaml/mpi/distributed_error.hpp>
#include <sphaml/mpi/hypre_system.hpp>
#include <sphaml/mpi/slab_assembly.hpp>
#include <sphaml/sphaml.hpp>

int main(int argc, char** argv)
{
    MPI_Init(&argc, &argv);
    HYPRE_Init();
    int rank = 0, ranks = 1;
    MPI_Comm_rank(MPI_COMM_WORLD, &rank);
    MPI_Comm_size(MPI_COMM_WORLD, &ranks);
    bool ok = false;
    {
        const sphaml::scene::c2_trigonometric<double, 3> c2;
        const auto slab = sphaml::mpi::assemble_lattice_slab<double, 3>(
            16, ranks, rank, {0.499999, 1}, c2, sphaml::sph::brookshaw_laplacian<sphaml::sph::quintic_spline<double, 3>>{});
        sphaml::mpi::hypre_system system(MPI_COMM_WORLD, slab);
        const auto rep = sphaml::mpi::boomeramg_pcg(system);
        const auto err = sphaml::mpi::measure_distributed_error(MPI_COMM_WORLD, slab, c2, system.solution_values());
        ok = rep.converged() && err.linf < 1e-2;
        if (rank == 0) {
            std::printf("consumer mpi, %d ranks: %s, %d iterations, Linf error %.3e\n", ranks,
                        sphaml::solver::to_string(rep.status), rep.iterations, err.linf);
            if (ok) std::printf("consumer mpi: converged\n");
        }
    }
    HYPRE_Finalize();
    MPI_Finalize();
    return ok ? 0 : 1;
}
