# gwflow_continuum: the paper's two-phase model — closures (header-only, templated for AD), the
# scene, the steady 1D problem and the nonlinear methods, case-file parsing.
add_library(gwflow_continuum
  src/grid.cpp
  src/local_physics.cpp
  src/nonlinear.cpp
  src/steady1d.cpp
  src/case_file.cpp
  src/sweep.cpp
  src/steady_profiles.cpp
  src/transient1d.cpp
  src/stability.cpp
  src/wave_stability.cpp
  src/long_wave.cpp
  src/foam_case.cpp
)
target_include_directories(gwflow_continuum PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(gwflow_continuum SYSTEM PRIVATE /usr/include/suitesparse)  # KLU (libsuitesparse-dev)
target_link_libraries(gwflow_continuum
  PUBLIC gwflow_io Eigen3::Eigen Ceres::ceres fmt::fmt
  PRIVATE SUNDIALS::ida_shared SUNDIALS::nvecserial_shared SUNDIALS::sunlinsolband_shared SUNDIALS::sunmatrixband_shared tomlplusplus::tomlplusplus klu amd colamd btf suitesparseconfig
  PRIVATE gwflow_warnings)
