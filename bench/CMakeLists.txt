# Benchmarks (option TSG_BUILD_BENCH; `make bench` builds build-bench in Release and runs
# bench/run.sh). They link the static library and may include private headers from src/.
set(TSG_BENCH_PROGRAMS bench_scale bench_ex1)
foreach(name ${TSG_BENCH_PROGRAMS})
  add_executable(${name} ${name}.c)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TSG_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS})
  if(TSG_OPENMP)
    target_link_libraries(${name} PRIVATE OpenMP::OpenMP_C)
  endif()
endforeach()

# Side by side with MuJoCo, only where Debian's libmujoco-dev (or another MuJoCo) is found.
find_package(mujoco QUIET)
if(mujoco_FOUND)
  add_executable(mujoco_compare mujoco_compare.c)
  target_include_directories(mujoco_compare PRIVATE ${PROJECT_SOURCE_DIR}/src ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(mujoco_compare PRIVATE ${TSG_WARN})
  target_compile_definitions(mujoco_compare PRIVATE _POSIX_C_SOURCE=200809L
    TSG_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(mujoco_compare PRIVATE tsgflow_static ${TSG_PRIVATE_LIBS} mujoco::mujoco)
  message(STATUS "bench: MuJoCo ${mujoco_VERSION} found, building mujoco_compare")
else()
  message(STATUS "bench: MuJoCo not found, mujoco_compare not built")
endif()
