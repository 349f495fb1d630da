add_executable(gwflow gwflow.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/solve.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/sweep.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/run.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/plane2d.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/restart.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/foam.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/case_input.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/shear.cpp
  ${PROJECT_SOURCE_DIR}/io/cli/compare.cpp ${PROJECT_SOURCE_DIR}/calibrate/cli/calibrate.cpp
  ${PROJECT_SOURCE_DIR}/coarsegrain/cli/cg.cpp
  ${PROJECT_SOURCE_DIR}/dem/cli/dem.cpp ${PROJECT_SOURCE_DIR}/calibrate/cli/closures.cpp)
target_compile_definitions(gwflow PRIVATE GWFLOW_VERSION="${PROJECT_VERSION}")
add_dependencies(gwflow gwflow_plane2d_petsc)  # loaded at run time by the (x, z) commands
target_link_libraries(gwflow PRIVATE gwflow_continuum gwflow_calibrate gwflow_coarsegrain gwflow_dem gwflow_io CLI11::CLI11 nlohmann_json::nlohmann_json gwflow_warnings)
if(MPI_CXX_FOUND)
  target_compile_definitions(gwflow PRIVATE GWFLOW_WITH_MPI)
  target_link_libraries(gwflow PRIVATE MPI::MPI_CXX)
endif()
