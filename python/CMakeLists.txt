# The `_dwell` extension module (pybind11): one binding file per C++ layer,
# mirroring include/dwell/. The pure-Python package in python/dwell/ wraps it
# (`import dwell`); tests run with PYTHONPATH=python:<build>/python.
#
# Built against Debian's interpreter (/usr/bin/python3 and python3-dev), not
# whatever `python3` comes first on PATH, so the module matches the numpy,
# pandas and distributed packages it is used with.
if(NOT DEFINED Python_EXECUTABLE)
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
if(NOT DEFINED PYTHON_EXECUTABLE)
  set(PYTHON_EXECUTABLE ${Python_EXECUTABLE})
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module REQUIRED)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 2.10 CONFIG REQUIRED)

# NO_EXTRAS: no LTO (the dwell layer libraries are not LTO objects, and LTO
# triples the link time); hidden visibility is set below instead.
pybind11_add_module(_dwell MODULE NO_EXTRAS
  src/module.cpp
  src/theory.cpp
  src/models.cpp
  src/regions.cpp
  src/learning.cpp
  src/estimation.cpp
  src/control.cpp
  src/planning.cpp
  src/supervisor.cpp
  src/sim.cpp
  src/scenario.cpp
  src/sweep.cpp)
target_include_directories(_dwell PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(_dwell PRIVATE dwell::scenario dwell::sim dwell::supervisor dwell::learning dwell::planning dwell::control
                                     dwell::estimation dwell::regions dwell::models dwell::theory
                                     nlohmann_json::nlohmann_json)
target_compile_definitions(_dwell PRIVATE DWELL_VERSION="${PROJECT_VERSION}")
# The bindings' own code at -O1 (a quarter less compile time than -O3, as the
# tests): what they call runs in the layer libraries, built with the preset's
# flags, and with -ffp-contract=off the level does not change a result.
target_compile_options(_dwell PRIVATE $<$<CONFIG:Release>:-O1>)
# Every binding file includes common.hpp (pybind11, its numpy and STL casters,
# nlohmann/json, Eigen through dwell/math/vector.hpp) and most include fields.hpp:
# parsed once, as a precompiled header (7 s of each file's 20 s of compile time).
target_precompile_headers(_dwell PRIVATE src/common.hpp src/fields.hpp)
# Compiled four binding files to a translation unit: the pybind11 machinery they
# share is instantiated once per unit, not per file (154 s of compile CPU for
# the twelve files one by one, 98 s in three units). Names at namespace scope
# are therefore unique across the files (kLearningWhose, not kWhose).
set_target_properties(_dwell PROPERTIES
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python
  CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON
  UNITY_BUILD ON
  UNITY_BUILD_BATCH_SIZE 4)

# cmake --install: the package and the module side by side (DWELL_INSTALL_PYTHONDIR).
install(TARGETS _dwell LIBRARY DESTINATION ${DWELL_INSTALL_PYTHONDIR})
install(DIRECTORY dwell DESTINATION ${DWELL_INSTALL_PYTHONDIR} PATTERN __pycache__ EXCLUDE)
