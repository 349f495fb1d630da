# gwflow_continuum: the paper's two-phase model — closures (header-only, templated for AD), the
# scene and the terms it needs (model/), grids and nonlinear methods (numerics/), the steady 1D
# problem and its solver (steady/), the transient column (transient/), linear stability
# (stability/), case-file parsing, the stress sweep and the OpenFOAM twin.
find_package(LAPACK REQUIRED)  # dggev: the depth-only spectrum's QZ (stability/qz.hpp)
add_library(gwflow_continuum
  src/model/local_physics.cpp
  src/model/homogeneous_shear.cpp
  src/numerics/grid.cpp
  src/numerics/nonlinear.cpp
  src/numerics/sparse_lu.cpp
  src/numerics/sparse_assembly.cpp
  src/steady/problem.cpp
  src/steady/diagnostics.cpp
  src/steady/profiles.cpp
  src/steady/scene_family.cpp
  src/steady/solve.cpp
  src/steady/carry.cpp
  src/steady/report_json.cpp
  src/steady/starts/column_from_rest.cpp
  src/steady/starts/transient_start.cpp
  src/steady/starts/depth_start.cpp
  src/steady/starts/homotopy_start.cpp
  src/steady/starts/coarse_start.cpp
  src/steady/starts/front_following_start.cpp
  src/transient/column.cpp
  src/plane2d/problem.cpp
  src/plane2d/backend_loader.cpp
  src/plane2d/linear_waves.cpp
  src/stability/depth_modes.cpp
  src/stability/qz.cpp
  src/stability/waves.cpp
  src/stability/long_wave.cpp
  src/case_file.cpp
  src/sweep.cpp
  src/foam_case.cpp
)
target_include_directories(gwflow_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(gwflow_continuum PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)  # the solver's internal headers
target_include_directories(gwflow_continuum SYSTEM PRIVATE /usr/include/suitesparse)  # KLU (libsuitesparse-dev)
target_link_libraries(gwflow_continuum
  PUBLIC gwflow_io Eigen3::Eigen Ceres::ceres fmt::fmt nlohmann_json::nlohmann_json
  PRIVATE ${CMAKE_DL_LIBS} ${LAPACK_LIBRARIES}
  PRIVATE SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared tomlplusplus::tomlplusplus klu amd colamd btf suitesparseconfig
  PRIVATE gwflow_warnings)

# The (x, z) model's PETSc half (Debian's petsc-dev: DMDA, TS, SNES, MUMPS, on Open MPI) as a
# module that gwflow_continuum loads on first use (src/plane2d/backend.hpp): PETSc's ~100 shared
# libraries are then loaded only by the commands that run the (x, z) model, not by every one.
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSc REQUIRED IMPORTED_TARGET PETSc)
find_package(MPI REQUIRED COMPONENTS C CXX)
add_library(gwflow_plane2d_petsc MODULE src/plane2d/integrate.cpp)
target_include_directories(gwflow_plane2d_petsc PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gwflow_plane2d_petsc PRIVATE gwflow_continuum PkgConfig::PETSc MPI::MPI_C gwflow_warnings)
target_compile_definitions(gwflow_continuum PRIVATE GWFLOW_PLANE2D_BACKEND_PATH="$<TARGET_FILE:gwflow_plane2d_petsc>")
