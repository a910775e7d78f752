cmake_minimum_required(VERSION 3.19)
# The version is defined once, in include/tsgflow.h (TSG_VERSION_MAJOR/MINOR/PATCH).
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/include/tsgflow.h TSG_VERSION_LINES
     REGEX "^#define TSG_VERSION_(MAJOR|MINOR|PATCH) [0-9]+$")
foreach(part MAJOR MINOR PATCH)
  string(REGEX MATCH "TSG_VERSION_${part} ([0-9]+)" _ "${TSG_VERSION_LINES}")
  set(TSG_VERSION_${part} "${CMAKE_MATCH_1}")
  if(NOT TSG_VERSION_${part} MATCHES "^[0-9]+$")
    message(FATAL_ERROR "include/tsgflow.h: no TSG_VERSION_${part}")
  endif()
endforeach()
project(tsgflow VERSION ${TSG_VERSION_MAJOR}.${TSG_VERSION_MINOR}.${TSG_VERSION_PATCH} LANGUAGES C)

set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_C_VISIBILITY_PRESET hidden)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo)
endif()

option(TSG_WERROR "Treat warnings as errors" OFF)
option(TSG_SANITIZE "Build with AddressSanitizer and UBSan" OFF)
option(TSG_BUILD_TESTS "Build the tests" ON)
option(TSG_BUILD_BENCH "Build the benchmarks" OFF)
option(TSG_BUILD_FUZZ "Build the libFuzzer targets (clang)" OFF)

include(GNUInstallDirs)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FYAML REQUIRED IMPORTED_TARGET libfyaml)
pkg_check_modules(LAPACKE REQUIRED IMPORTED_TARGET lapacke)
find_library(SUNDIALS_ARKODE sundials_arkode REQUIRED)
find_library(SUNDIALS_CVODE sundials_cvode REQUIRED)
find_library(SUNDIALS_NVEC sundials_nvecserial REQUIRED)
find_library(SUNDIALS_DENSE sundials_sunlinsoldense REQUIRED)
find_library(SUNDIALS_DENSEMAT sundials_sunmatrixdense REQUIRED)
find_library(KLU_LIB klu REQUIRED)
find_library(AMD_LIB amd REQUIRED)
find_library(COLAMD_LIB colamd REQUIRED)
find_library(BTF_LIB btf REQUIRED)
find_library(SSCONFIG_LIB suitesparseconfig REQUIRED)
find_library(BLAS_LIB openblas)
find_path(KLU_INCLUDE klu.h PATH_SUFFIXES suitesparse REQUIRED)

set(TSG_WARN -Wall -Wextra -Wpedantic -Wshadow -Wmissing-prototypes -Wstrict-prototypes)
option(TSG_CONVERSION "Also warn about implicit conversions that may change a value (-Wconversion)" OFF)
if(TSG_CONVERSION)
  list(APPEND TSG_WARN -Wconversion)
endif()
if(TSG_WERROR)
  list(APPEND TSG_WARN -Werror)
endif()
# Optimisation (measured in docs/benchmarks.md §2): -O3 in RelWithDebInfo too (CMake's
# default there is -O2, where the class-1 right-hand side took 85 ns per bar against 64),
# GCC's basic-block vectoriser off in the library (tsg_library: its packing of 3-vectors
# cost 2 ns per bar) and link-time optimisation in Release builds (3 ns more).
add_compile_options($<$<CONFIG:RelWithDebInfo>:-O3>)
option(TSG_LTO "Link-time optimisation in Release builds" ON)
if(TSG_LTO AND CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT TSG_SANITIZE)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT tsg_ipo LANGUAGES C)
  if(tsg_ipo)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
  endif()
endif()
set(TSG_SAN_FLAGS "")
if(TSG_SANITIZE)
  set(TSG_SAN_FLAGS -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_compile_options(${TSG_SAN_FLAGS})
  add_link_options(${TSG_SAN_FLAGS})
endif()

# ---- the core library: every .c under src/ (it never links PLplot: see plot/) ----
file(GLOB_RECURSE TSG_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/src/*.c)
# src/output/hdf5.c is the HDF5 module libtsgflow-hdf5.so, not the library (outputs block)
list(REMOVE_ITEM TSG_SOURCES ${PROJECT_SOURCE_DIR}/src/output/hdf5.c)
set(TSG_PRIVATE_LIBS PkgConfig::FYAML PkgConfig::LAPACKE
    ${SUNDIALS_ARKODE} ${SUNDIALS_CVODE} ${SUNDIALS_DENSE} ${SUNDIALS_DENSEMAT} ${SUNDIALS_NVEC}
    ${KLU_LIB} ${AMD_LIB} ${COLAMD_LIB} ${BTF_LIB} ${SSCONFIG_LIB} m)
if(BLAS_LIB)
  list(APPEND TSG_PRIVATE_LIBS ${BLAS_LIB})
endif()

function(tsg_library name type)
  add_library(${name} ${type} ${TSG_SOURCES})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${PROJECT_SOURCE_DIR}/src ${KLU_INCLUDE})
  target_compile_options(${name} PRIVATE ${TSG_WARN} -ffp-contract=off
                         $<$<C_COMPILER_ID:GNU>:-fno-tree-slp-vectorize>)
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name} PRIVATE ${TSG_PRIVATE_LIBS})
  set_target_properties(${name} PROPERTIES OUTPUT_NAME tsgflow)
endfunction()

tsg_library(tsgflow_static STATIC)
tsg_library(tsgflow_shared SHARED)
set_target_properties(tsgflow_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_definitions(tsgflow_shared PRIVATE TSG_BUILD_SHARED)
add_library(tsgflow::tsgflow ALIAS tsgflow_shared)

# ---- the plot library libtsgflow-plot (plot/) ----
add_subdirectory(plot)

# ---- command line ----
# Two programs from cli/ (issue #12 §1, docs/benchmarks.md §4): tsgflow-full has every
# command, with the figures (libtsgflow-plot: PLplot) and OpenBLAS; tsgflow has check, run,
# generate and sweep and hands every other command to tsgflow-full beside it (cli/main.c),
# so that a run maps neither PLplot nor OpenBLAS nor HDF5 (the start-up block at the end
# links it from static archives).
file(GLOB TSG_CLI_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/cli/*.c)
set(TSG_CLI_LIGHT_SOURCES main.c check.c generate.c run.c rundir.c sweep.c)
list(TRANSFORM TSG_CLI_LIGHT_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/cli/)
add_executable(tsgflow_full ${TSG_CLI_SOURCES})
add_executable(tsgflow ${TSG_CLI_LIGHT_SOURCES})
foreach(tgt tsgflow tsgflow_full)
  # the command line is a client of the public headers (include/, via the libraries) only
  target_include_directories(${tgt} PRIVATE ${PROJECT_SOURCE_DIR}/cli)
  target_compile_options(${tgt} PRIVATE ${TSG_WARN})
  target_compile_definitions(${tgt} PRIVATE _POSIX_C_SOURCE=200809L)
endforeach()
set_target_properties(tsgflow_full PROPERTIES OUTPUT_NAME tsgflow-full)
target_compile_definitions(tsgflow PRIVATE TSG_CLI_LIGHT)
target_link_libraries(tsgflow_full PRIVATE tsgflow_plot_static tsgflow_static ${TSG_PRIVATE_LIBS})
target_link_libraries(tsgflow PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS})
add_dependencies(tsgflow tsgflow_full) # `tsgflow plot` needs it
install(TARGETS tsgflow_full RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ---- install and package files (written after every dependency block below) ----
include(cmake/package.cmake)

if(TSG_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TSG_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(TSG_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# ---- statics (H7, issue #14): GLPK for the feasible-prestress linear programme ----
find_library(GLPK_LIB glpk REQUIRED)
find_path(GLPK_INCLUDE glpk.h REQUIRED)
foreach(tgt tsgflow_static tsgflow_shared)
  target_include_directories(${tgt} PRIVATE ${GLPK_INCLUDE})
  target_link_libraries(${tgt} PRIVATE ${GLPK_LIB})
endforeach()
install(FILES include/tsgflow_statics.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# ---- end statics ----
# ---- outputs (H6, issue #13): HDF5 for results.h5 (Debian libhdf5-dev, serial) ----
# libtsgflow does not link HDF5 (issue #12 §1: libhdf5 maps some 40 libraries, libcurl,
# OpenSSL, GnuTLS, Kerberos among them, in every process): src/output/hdf5.c is the module
# libtsgflow-hdf5.so, installed beside the library and loaded on first use of results.h5
# by src/output/h5load.c (src/output/h5mod.h). tsgflow_hdf5_builtin is the same code as an
# object library, for programs of this build that write or read results.h5 without
# loading anything (tests, benchmarks, fuzzers).
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET GLOBAL hdf5-serial)
add_library(tsgflow_hdf5 MODULE src/output/hdf5.c)
add_library(tsgflow_hdf5_builtin OBJECT src/output/hdf5.c)
foreach(tgt tsgflow_hdf5 tsgflow_hdf5_builtin)
  target_include_directories(${tgt} PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_SOURCE_DIR}/src)
  target_compile_options(${tgt} PRIVATE ${TSG_WARN})
  target_compile_definitions(${tgt} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${tgt} PUBLIC PkgConfig::HDF5)
endforeach()
set_target_properties(tsgflow_hdf5 PROPERTIES OUTPUT_NAME tsgflow-hdf5 PREFIX lib)
if(NOT TSG_SANITIZE) # HDF5 and libc, nothing of libtsgflow (a sanitizer's runtime may come later)
  target_link_options(tsgflow_hdf5 PRIVATE -Wl,--no-undefined)
endif()
target_compile_definitions(tsgflow_hdf5_builtin PRIVATE TSGO_H5_BUILTIN)
# the loader's reference is weak: make an archive holding these objects give them up
target_link_options(tsgflow_hdf5_builtin INTERFACE -Wl,--undefined=tsgo_h5_builtin)
install(TARGETS tsgflow_hdf5 LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
# where the loader looks (h5load.c): beside libtsgflow or the program, bin/ -> lib/, LIBDIR
file(RELATIVE_PATH TSG_BIN_TO_LIB ${CMAKE_INSTALL_FULL_BINDIR} ${CMAKE_INSTALL_FULL_LIBDIR})
set_source_files_properties(src/output/h5load.c PROPERTIES COMPILE_DEFINITIONS
  "TSG_H5_MODULE_FILE=\"libtsgflow-hdf5.so\";TSG_H5_BIN_TO_LIB=\"${TSG_BIN_TO_LIB}\";TSG_H5_LIBDIR=\"${CMAKE_INSTALL_FULL_LIBDIR}\"")
foreach(tgt tsgflow_static tsgflow_shared)
  target_link_libraries(${tgt} PRIVATE ${CMAKE_DL_LIBS})
endforeach()
add_dependencies(tsgflow_shared tsgflow_hdf5)
add_dependencies(tsgflow tsgflow_hdf5)
# the fuzzing libraries (fuzz/, added above) compile the same sources: same dependencies
foreach(tgt tsgflow_fuzzlib tsgflow_replaylib)
  if(TARGET ${tgt})
    target_include_directories(${tgt} PRIVATE ${GLPK_INCLUDE})
    target_link_libraries(${tgt} PUBLIC ${GLPK_LIB} tsgflow_hdf5_builtin ${CMAKE_DL_LIBS})
  endif()
endforeach()
foreach(tgt output_test_output output_test_locale) # they write results.h5 (and read it)
  if(TARGET ${tgt})
    target_link_libraries(${tgt} PRIVATE tsgflow_hdf5_builtin)
  endif()
endforeach()
if(TSG_BUILD_BENCH) # an HDF5 row against a right-hand side (public API only)
  add_executable(bench_output bench/bench_output.c)
  target_compile_options(bench_output PRIVATE ${TSG_WARN})
  target_compile_definitions(bench_output PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(bench_output PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS} tsgflow_hdf5_builtin)
endif()
install(FILES include/tsgflow_output.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
# ---- end outputs ----
# ---- bindings (H8): Python package, Octave/MATLAB MEX gateway ----
add_subdirectory(python)
if(EXISTS ${PROJECT_SOURCE_DIR}/octave/CMakeLists.txt)
  add_subdirectory(octave)
endif()
# sweeps under mpirun: the helper tsgflow-mpi (cli/sweep.c with TSG_SWEEP_MPI), so that
# tsgflow itself never links MPI; `tsgflow sweep` hands over to it when started by mpirun
find_package(MPI COMPONENTS C)
if(MPI_C_FOUND)
  add_executable(tsgflow-mpi cli/sweep.c)
  target_compile_options(tsgflow-mpi PRIVATE ${TSG_WARN})
  target_compile_definitions(tsgflow-mpi PRIVATE TSG_SWEEP_MPI _POSIX_C_SOURCE=200809L)
  target_link_libraries(tsgflow-mpi PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS} MPI::MPI_C)
  add_dependencies(tsgflow tsgflow-mpi)
  install(TARGETS tsgflow-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
else()
  message(STATUS "tsgflow: no MPI (libopenmpi-dev): sweeps run in local processes only")
endif()
# ---- end bindings ----
# ---- ThreadSanitizer test of the thread model (H2): after every block that adds to the
# library (HDF5), since it rebuilds the library with -fsanitize=thread ----
if(TSG_BUILD_TESTS)
  add_subdirectory(tests/integration)
endif()
# ---- end ThreadSanitizer test ----
# ---- start-up of the CLI (H3, issue #12 §1; measured in docs/benchmarks.md §4) ----
# tsgflow-full: LAPACKE and OpenBLAS linked statically. As shared libraries they cost every
# process ~15 M instructions of symbol resolution before main (OpenBLAS's relocations,
# LAPACKE's BIND_NOW slots); from their Debian archives, none. ~25 MB of binary (OpenBLAS's
# kernels for every x86-64 CPU). Off: -DTSG_STATIC_LAPACK=OFF.
option(TSG_STATIC_LAPACK "Link LAPACKE and OpenBLAS statically into tsgflow-full" ON)
find_package(Threads)
find_library(TSG_LAPACKE_A NAMES liblapacke.a)
find_library(TSG_OPENBLAS_A NAMES libopenblas.a)
find_library(TSG_GFORTRAN_LIB NAMES gfortran libgfortran.so.5)
if(TSG_STATIC_LAPACK AND NOT TSG_SANITIZE)
  if(TSG_LAPACKE_A AND TSG_OPENBLAS_A AND TSG_GFORTRAN_LIB AND Threads_FOUND)
    get_target_property(tsg_cli_libs tsgflow_full LINK_LIBRARIES)
    list(FIND tsg_cli_libs tsgflow_static tsg_at)
  endif()
  if(DEFINED tsg_at AND tsg_at GREATER -1)
    math(EXPR tsg_at "${tsg_at} + 1")
    list(INSERT tsg_cli_libs ${tsg_at} ${TSG_LAPACKE_A} ${TSG_OPENBLAS_A} ${TSG_GFORTRAN_LIB}
         Threads::Threads)
    set_target_properties(tsgflow_full PROPERTIES LINK_LIBRARIES "${tsg_cli_libs}")
    # --as-needed drops the shared copies; the export lets tsgi_dyn_create find
    # openblas_set_num_threads with dlsym as it does in the shared library
    target_link_options(tsgflow_full PRIVATE -Wl,--as-needed
                        -Wl,--export-dynamic-symbol=openblas_set_num_threads)
    message(STATUS "tsgflow-full: LAPACKE and OpenBLAS linked statically")
  endif()
endif()
# tsgflow (check, run, generate, sweep): every dependency from its Debian archive where one
# is installed, so that only libc and libm are loaded at start, and Debian's reference
# LAPACK and BLAS instead of OpenBLAS (OpenBLAS's start-up, its thread and its 25 MB cost
# ~2 ms per process; the run path uses no dense LAPACK unless --solver lu/pi asks for it,
# the dense commands run in tsgflow-full). cli/static/fortran_rt.c stands in for the
# three GNU Fortran run-time symbols reference LAPACK needs (libgfortran's start-up and
# libquadmath's printf hooks slow every later printf of a number). Any archive not found
# is taken as a shared library (--as-needed keeps only what is used).
# Off: -DTSG_CLI_STATIC=OFF (then tsgflow links as tsgflow_static's consumers do).
option(TSG_CLI_STATIC "Link the tsgflow program from static archives" ON)
if(TSG_CLI_STATIC AND NOT TSG_SANITIZE)
  set(tsg_archives "")
  set(tsg_missing "")
  foreach(name sundials_arkode sundials_cvode sundials_sunlinsoldense sundials_sunmatrixdense
          sundials_nvecserial klu btf amd colamd suitesparseconfig glpk gmp ltdl z fyaml)
    find_library(TSG_ARCHIVE_${name} NAMES lib${name}.a)
    if(TSG_ARCHIVE_${name})
      list(APPEND tsg_archives ${TSG_ARCHIVE_${name}})
    else()
      list(APPEND tsg_missing ${name})
    endif()
  endforeach()
  set(tsg_blas "")
  if(TSG_LAPACKE_A)
    get_filename_component(tsg_dir ${TSG_LAPACKE_A} DIRECTORY)
    find_library(TSG_REFLAPACK_A NAMES liblapack.a PATHS ${tsg_dir}/lapack NO_DEFAULT_PATH)
    find_library(TSG_REFBLAS_A NAMES libblas.a PATHS ${tsg_dir}/blas NO_DEFAULT_PATH)
    execute_process(COMMAND ${CMAKE_C_COMPILER} -print-file-name=libgfortran.a
                    OUTPUT_VARIABLE tsg_gfortran_a OUTPUT_STRIP_TRAILING_WHITESPACE)
    if(NOT IS_ABSOLUTE "${tsg_gfortran_a}")
      set(tsg_gfortran_a ${TSG_GFORTRAN_LIB})
    endif()
    if(TSG_REFLAPACK_A AND TSG_REFBLAS_A)
      target_sources(tsgflow PRIVATE ${PROJECT_SOURCE_DIR}/cli/static/fortran_rt.c)
      set(tsg_blas ${TSG_LAPACKE_A} ${TSG_REFLAPACK_A} ${TSG_REFBLAS_A} ${tsg_gfortran_a})
      set(tsg_blas_name "reference LAPACK/BLAS")
    elseif(TSG_OPENBLAS_A AND TSG_GFORTRAN_LIB)
      set(tsg_blas ${TSG_LAPACKE_A} ${TSG_OPENBLAS_A} ${TSG_GFORTRAN_LIB})
      set(tsg_blas_name "OpenBLAS")
      target_link_options(tsgflow PRIVATE -Wl,--export-dynamic-symbol=openblas_set_num_threads)
    endif()
  endif()
  if(NOT tsg_blas)
    set(tsg_blas_name "shared LAPACK")
  endif()
  set_target_properties(tsgflow PROPERTIES LINK_LIBRARIES
    "tsgflow_static;-Wl,--start-group;${tsg_blas};${tsg_archives};-Wl,--end-group;${TSG_PRIVATE_LIBS};${GLPK_LIB};${CMAKE_DL_LIBS};Threads::Threads")
  target_link_options(tsgflow PRIVATE -Wl,--as-needed -static-libgcc)
  message(STATUS "tsgflow: static archives, ${tsg_blas_name}; shared: ${tsg_missing}")
endif()
# ---- end start-up ----
