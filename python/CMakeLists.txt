# Python bindings (H8, issue #15): the extension _tsgflow and the package tsgflow in
# ${PROJECT_BINARY_DIR}/python/tsgflow, importable with PYTHONPATH=build/python.
# Debian's interpreter (/usr/bin/python3, with python3-dev and python3-numpy) is preferred
# over others on PATH; without Python 3 development files and NumPy the bindings are off.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
if(NOT Python3_FOUND OR NOT Python3_NumPy_FOUND)
  message(STATUS "tsgflow: Python bindings off (need python3-dev and python3-numpy)")
  return()
endif()
message(STATUS "tsgflow: Python bindings for ${Python3_EXECUTABLE} ${Python3_VERSION}")

set(TSG_PY_DIR ${PROJECT_BINARY_DIR}/python/tsgflow)
file(GLOB TSG_PY_C CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.c)
Python3_add_library(_tsgflow MODULE ${TSG_PY_C})
target_compile_options(_tsgflow PRIVATE ${TSG_WARN})
target_compile_definitions(_tsgflow PRIVATE _POSIX_C_SOURCE=200809L)
target_link_libraries(_tsgflow PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS} Python3::NumPy)
set_target_properties(_tsgflow PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${TSG_PY_DIR}
                      C_VISIBILITY_PRESET hidden)

file(GLOB TSG_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tsgflow/*.py)
set(TSG_PY_COPIES "")
foreach(f ${TSG_PY_FILES})
  get_filename_component(n ${f} NAME)
  add_custom_command(OUTPUT ${TSG_PY_DIR}/${n} COMMAND ${CMAKE_COMMAND} -E copy ${f} ${TSG_PY_DIR}/${n}
                     DEPENDS ${f})
  list(APPEND TSG_PY_COPIES ${TSG_PY_DIR}/${n})
endforeach()
add_custom_target(tsgflow_python ALL DEPENDS _tsgflow ${TSG_PY_COPIES})

# where Debian's python3 looks: /usr/lib/python3/dist-packages for the system prefix,
# PREFIX/lib/python3.X/dist-packages otherwise (/usr/local/lib/python3.11/dist-packages)
if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(TSG_PY_DEFAULT lib/python3/dist-packages)
else()
  set(TSG_PY_DEFAULT lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages)
endif()
set(TSG_PYTHON_INSTALL_DIR ${TSG_PY_DEFAULT} CACHE STRING "where the tsgflow package is installed")
install(TARGETS _tsgflow LIBRARY DESTINATION ${TSG_PYTHON_INSTALL_DIR}/tsgflow)
install(FILES ${TSG_PY_FILES} DESTINATION ${TSG_PYTHON_INSTALL_DIR}/tsgflow)

if(TSG_BUILD_TESTS)
  add_test(NAME python_pytest
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 300 LABELS python
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;TSGFLOW_BIN=$<TARGET_FILE:tsgflow>;TSG_SOURCE_DIR=${PROJECT_SOURCE_DIR};PYTHONDONTWRITEBYTECODE=1")
endif()
if(TSG_BUILD_TESTS)
  # the same controller in C, for tests/python (a Python controller must move the model alike)
  add_executable(pyctl_reference ${PROJECT_SOURCE_DIR}/tests/python/ctl_reference.c)
  target_compile_options(pyctl_reference PRIVATE ${TSG_WARN})
  target_link_libraries(pyctl_reference PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS})
  set_property(TEST python_pytest APPEND PROPERTY ENVIRONMENT "TSG_PYCTL_REF=$<TARGET_FILE:pyctl_reference>")
endif()

# Under ASan the extension is loaded into Debian's uninstrumented interpreter: the ASan
# runtime must come first (LD_PRELOAD). CPython keeps interned objects and module state
# until exit by design, so leak detection is off for the interpreter process; the
# library's own leaks are checked by the C tests and by the 1,000-call RSS test here.
if(TSG_BUILD_TESTS AND TSG_SANITIZE AND CMAKE_C_COMPILER_ID STREQUAL "GNU")
  execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libasan.so
                  OUTPUT_VARIABLE TSG_LIBASAN OUTPUT_STRIP_TRAILING_WHITESPACE)
  set_property(TEST python_pytest APPEND PROPERTY ENVIRONMENT
               "LD_PRELOAD=${TSG_LIBASAN}"
               "ASAN_OPTIONS=detect_leaks=0:quarantine_size_mb=0:thread_local_quarantine_size_kb=0")
endif()
