# gwflow_calibrate: fitting case parameters to profiles (Ceres) with the steady solver in the loop,
# and the closure checks against coarse-grained fields.
add_library(gwflow_calibrate src/calibration.cpp src/closure_check.cpp)
target_include_directories(gwflow_calibrate PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(gwflow_calibrate PUBLIC gwflow_continuum gwflow_io gwflow_coarsegrain Ceres::ceres PRIVATE gwflow_warnings)
