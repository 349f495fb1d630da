add_executable(gwflow gwflow.cpp ${PROJECT_SOURCE_DIR}/continuum/cli/solve.cpp)
target_compile_definitions(gwflow PRIVATE GWFLOW_PLOT_SCRIPT="${PROJECT_SOURCE_DIR}/tools/plot_profiles.py")
target_link_libraries(gwflow PRIVATE gwflow_continuum gwflow_io CLI11::CLI11 nlohmann_json::nlohmann_json gwflow_warnings)
