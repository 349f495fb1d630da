find_package(benchmark REQUIRED)
add_executable(bench_steady bench_steady.cpp)
target_compile_definitions(bench_steady PRIVATE GWFLOW_CASES_DIR="${PROJECT_SOURCE_DIR}/cases")
target_link_libraries(bench_steady PRIVATE gwflow_continuum benchmark::benchmark gwflow_warnings)
