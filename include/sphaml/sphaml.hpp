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
#include "sph/linear_system.hpp"
#include "sph/particle_set.hpp"
#include "sph/poisson_assembly.hpp"
#include "sph/quintic_spline.hpp"
#include "sph/wendland_c2.hpp"

#include "scene/discretization_error.hpp"
#include "scene/paper_cases.hpp"
#include "scene/scene.hpp"

#include "sparse/csr_matrix.hpp"
#include "sparse/spmv.hpp"
#include "sparse/vector_ops.hpp"

#include "smoother/gauss_seidel.hpp"
#include "smoother/gauss_seidel_silva.hpp"

#include "solver/convergence_monitor.hpp"
#include "solver/single_level.hpp"
#include "solver/solve_report.hpp"
