# The Python module `dissel` (docs/python.md), built into build/python/ so that
# PYTHONPATH=build/python python3 -c "import dissel" works after scripts/build.sh.
# NO_EXTRAS: no link-time optimisation of the module (a serial LTO link that would cost the
# build more than it gains glue code).
pybind11_add_module(dissel_python NO_EXTRAS dissel_module.cpp)
set_target_properties(dissel_python PROPERTIES OUTPUT_NAME dissel LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
# Its own unit is pybind11 glue, like the program's: the driver flags (CMakeLists.txt).
target_link_libraries(dissel_python PRIVATE dissel::dissel dissel::calibration dissel::report dissel_warnings dissel_driver_flags)
# Installed where that Python finds it under the prefix (Debian: lib/python3.X/dist-packages).
set(DISSEL_PYTHON_INSTALL_DIR lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages
    CACHE PATH "Where cmake --install puts the Python module, relative to the prefix")
install(TARGETS dissel_python LIBRARY DESTINATION ${DISSEL_PYTHON_INSTALL_DIR})
