# gwflow_coarsegrain: LIGGGHTS dump readers, kernels, per-frame fields, block averaging, and the
# driver that turns dumps into Profiles (the type the solver writes).
find_package(OpenMP REQUIRED)  # frames are parsed and coarse-grained in parallel
add_library(gwflow_coarsegrain src/dump.cpp src/fields.cpp src/block_average.cpp src/coarse_grain.cpp src/kernel_view.cpp)
target_include_directories(gwflow_coarsegrain PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gwflow_coarsegrain PUBLIC gwflow_io fmt::fmt PRIVATE nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX gwflow_warnings)
