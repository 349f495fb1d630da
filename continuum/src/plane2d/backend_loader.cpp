// integrate.hpp's API for the rest of gwflow: the PETSc module (backend.hpp) loaded on first use,
// from $GWFLOW_PLANE2D_BACKEND, else where the build put it (GWFLOW_PLANE2D_BACKEND_PATH).
#include <dlfcn.h>
#include <fmt/core.h>

#include <cstdlib>
#include <stdexcept>
#include <string>

#include "plane2d/backend.hpp"

namespace gwflow {
namespace {

const Plane2dBackend& backend() {
  static const Plane2dBackend* loaded = [] {
    const char* given = std::getenv("GWFLOW_PLANE2D_BACKEND");
    const std::string path = given && *given ? given : GWFLOW_PLANE2D_BACKEND_PATH;
    void* module = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (!module)
      throw std::runtime_error(fmt::format("the (x, z) model's PETSc module could not be loaded ({}); set "
                                           "GWFLOW_PLANE2D_BACKEND to libgwflow_plane2d_petsc.so's path",
                                           dlerror()));
    using Entry = const Plane2dBackend* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(module, "gwflow_plane2d_backend"));
    if (!entry) throw std::runtime_error(fmt::format("{} has no gwflow_plane2d_backend entry point", path));
    return entry();
  }();
  return *loaded;
}

}  // namespace

std::string petsc_version() { return backend().petsc_version(); }

PetscSession::PetscSession() { backend().initialize(&rank_, &size_); }

PetscSession::~PetscSession() { backend().finalize(); }

bool PetscSession::all(bool flag) const { return backend().all(flag); }

PlaneReport integrate_plane(const PlaneProblem& problem, std::vector<double>& state, const PlaneOptions& options) {
  return backend().integrate(problem, state, options);
}

Eigen::MatrixXd plane_jacobian(const PlaneProblem& problem, const std::vector<double>& y, const std::vector<double>& yp,
                               double shift) {
  return backend().jacobian(problem, y, yp, shift);
}

}  // namespace gwflow
