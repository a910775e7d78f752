# libtsgflow-plot: the figures (PLplot). It stands on the public header tsgflow.h only
# (include/ is its one include path besides plot/ itself), and it is the only target of
# the project that links PLplot: libtsgflow does not.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot)
set_property(GLOBAL PROPERTY TSG_PC_MODULE_PLPLOT plplot) # for the package files
file(GLOB TSG_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)

function(tsg_plot_library name type core)
  add_library(${name} ${type} ${TSG_PLOT_SOURCES})
  target_include_directories(${name}
    PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
    PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_options(${name} PRIVATE ${TSG_WARN})
  target_compile_definitions(${name} PRIVATE _POSIX_C_SOURCE=200809L)
  target_link_libraries(${name} PUBLIC ${core} PRIVATE PkgConfig::PLPLOT m)
  set_target_properties(${name} PROPERTIES OUTPUT_NAME tsgflow-plot)
endfunction()

tsg_plot_library(tsgflow_plot_static STATIC tsgflow_static)
tsg_plot_library(tsgflow_plot_shared SHARED tsgflow_shared)
set_target_properties(tsgflow_plot_shared PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
add_library(tsgflow::plot ALIAS tsgflow_plot_shared)
