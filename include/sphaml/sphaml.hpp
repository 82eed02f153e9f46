#pragma once
/// \file
/// Convenience umbrella: the whole public API. Library headers never include it.

#include "core/error.hpp"
#include "core/scalar.hpp"
#include "core/stopwatch.hpp"

#include "sph/brookshaw_laplacian.hpp"
#include "sph/canonical_disorder.hpp"
#include "sph/cell_list.hpp"
#include "sph/cubic_spline.hpp"
#include "sph/lattice.hpp"
#include "sph/least_squares_laplacian.hpp"
#include "sph/linear_system.hpp"
#include "sph/particle_set.hpp"
#include "sph/poisson_assembly.hpp"
#include "sph/quintic_spline.hpp"
#include "sph/wendland_c2.hpp"

#include "scene/discretization_error.hpp"
#include "scene/paper_cases.hpp"
#include "scene/scene.hpp"

#include "sparse/csr_matrix.hpp"
#include "sparse/spgemm.hpp"
#include "sparse/spmv.hpp"
#include "sparse/transpose.hpp"
#include "sparse/vector_ops.hpp"

#include "smoother/damped_jacobi.hpp"
#include "smoother/gauss_seidel.hpp"
#include "smoother/gauss_seidel_silva.hpp"
#include "smoother/symmetric_gauss_seidel.hpp"

#include "aml/coarse/dense_lu.hpp"
#include "aml/cycle.hpp"
#include "aml/hierarchy.hpp"
#include "aml/interpolation/direct_interpolation.hpp"
#include "aml/interpolation/extended_i_interpolation.hpp"
#include "aml/interpolation/standard_interpolation.hpp"
#include "aml/policies.hpp"
#include "aml/split/cf_splitting.hpp"
#include "aml/split/ruge_stueben_split.hpp"
#include "aml/strength/classical_strength.hpp"
#include "aml/strength/strength_graph.hpp"

#include "solver/aml_solver.hpp"
#include "solver/bicgstab.hpp"
#include "solver/conjugate_gradient.hpp"
#include "solver/convergence_monitor.hpp"
#include "solver/gmres.hpp"
#include "solver/single_level.hpp"
#include "solver/solve_report.hpp"
