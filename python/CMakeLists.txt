# The Python module `gwflow` (pybind11), built for Debian's /usr/bin/python3 (whose numpy and
# matplotlib the rest of the project uses), when pybind11 is installed.
pybind11_add_module(gwflow_python MODULE gwflow_module.cpp)
target_link_libraries(gwflow_python PRIVATE gwflow_continuum gwflow_io)
set_target_properties(gwflow_python PROPERTIES OUTPUT_NAME gwflow LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
