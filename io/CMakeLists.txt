# gwflow_io: the Profiles type shared by the solver and the coarse-graining, with its CSV and HDF5
# reader and writer.
add_library(gwflow_io src/profiles.cpp src/field_series.cpp src/csv_table.cpp src/output_dir.cpp src/interrupt.cpp src/plot.cpp src/progress.cpp src/heartbeat.cpp src/schema.cpp src/result_keys.cpp)
target_include_directories(gwflow_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(gwflow_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
target_link_libraries(gwflow_io PUBLIC fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json PRIVATE ${HDF5_C_LIBRARIES} gwflow_warnings)
target_compile_definitions(gwflow_io PRIVATE GWFLOW_TOOLS_DIR="${PROJECT_SOURCE_DIR}/tools")  # the matplotlib scripts
