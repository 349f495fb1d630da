#pragma once
// The (x, z) model's PETSc half (integrate.cpp) as a module of its own, loaded on first use
// (backend_loader.cpp): PETSc brings ~100 shared libraries whose loading took ~0.07 s from every
// gwflow command, most of which never touch the (x, z) model. The module exports one C entry
// point that gives these functions; integrate.hpp's API forwards to them.
#include <Eigen/Core>

#include <string>
#include <vector>

#include "gwflow/continuum/plane2d/integrate.hpp"

namespace gwflow {

struct Plane2dBackend {
  std::string (*petsc_version)();
  void (*initialize)(int* rank, int* size);  // PetscInitialize (MPI_Init where not yet done)
  void (*finalize)();
  bool (*all)(bool flag);
  PlaneReport (*integrate)(const PlaneProblem& problem, std::vector<double>& state, const PlaneOptions& options);
  Eigen::MatrixXd (*jacobian)(const PlaneProblem& problem, const std::vector<double>& y, const std::vector<double>& yp,
                              double shift);
};

}  // namespace gwflow

// The module's entry point (dlsym'd by name).
extern "C" const gwflow::Plane2dBackend* gwflow_plane2d_backend();
