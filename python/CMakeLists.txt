# The Python package `volvis`, assembled in <build>/python/volvis: the pure-Python files
# of python/volvis/ and the extension _volvis (python/volvis_module.cpp), built with
# pybind11 for one Python, by default Debian's /usr/bin/python3 (whatever python3 comes
# first on PATH may be another one, without Debian's NumPy). Point PYTHONPATH at
# <build>/python, or let scripts/setup.sh put it on python3's path.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python to build volvis for")
endif()
find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 2.10 REQUIRED CONFIG)

set(VOLVIS_PYTHON_PACKAGE "${CMAKE_BINARY_DIR}/python/volvis")
pybind11_add_module(volvis_python MODULE NO_EXTRAS volvis_module.cpp)
set_target_properties(volvis_python PROPERTIES
    OUTPUT_NAME _volvis
    LIBRARY_OUTPUT_DIRECTORY "${VOLVIS_PYTHON_PACKAGE}")
target_link_libraries(volvis_python PRIVATE volvis_lib)
# The library's symbols stay inside the module, so that its calls bind directly rather
# than through the PLT, as in the volvis executable.
target_link_options(volvis_python PRIVATE -Wl,--exclude-libs,ALL)

file(GLOB VOLVIS_PYTHON_FILES CONFIGURE_DEPENDS volvis/*.py)
set(VOLVIS_PYTHON_COPIES)
foreach(file ${VOLVIS_PYTHON_FILES})
  get_filename_component(name "${file}" NAME)
  add_custom_command(OUTPUT "${VOLVIS_PYTHON_PACKAGE}/${name}"
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different "${file}"
                             "${VOLVIS_PYTHON_PACKAGE}/${name}"
                     DEPENDS "${file}")
  list(APPEND VOLVIS_PYTHON_COPIES "${VOLVIS_PYTHON_PACKAGE}/${name}")
endforeach()
add_custom_target(volvis_python_files ALL DEPENDS ${VOLVIS_PYTHON_COPIES})
add_dependencies(volvis_python volvis_python_files)

# The pytest suite, one ctest test per file, against the package built here and the
# volvis command beside it. Like the C++ tests, those on the shared datasets skip when
# the datasets are missing, and fail instead under CI=true.
file(GLOB VOLVIS_PYTHON_TESTS CONFIGURE_DEPENDS tests/test_*.py)
foreach(test ${VOLVIS_PYTHON_TESTS})
  get_filename_component(name "${test}" NAME_WE)
  add_test(NAME python.${name}
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider "${test}"
           WORKING_DIRECTORY "${CMAKE_SOURCE_DIR}")
  set_tests_properties(python.${name} PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;VOLVIS_BINARY=$<TARGET_FILE:volvis>;VOLVIS_DATASETS=${VOLVIS_DATASETS}")
endforeach()
