# Install rules and the package files (CMake config + pkg-config), written at the END of
# the root directory (cmake_language(DEFER)), so that the dependency blocks appended to
# the root CMakeLists.txt by later features are all seen.
#
# Static linking: a consumer of libtsgflow.a needs every private dependency. They are read
# from the libraries' LINK_LIBRARIES: an imported target PkgConfig::X (pkg_check_modules
# with IMPORTED_TARGET) becomes `pkg_check_modules(X REQUIRED IMPORTED_TARGET module)` in
# tsgflowConfig.cmake (after find_dependency(PkgConfig)) and `module` in the .pc file's
# Requires.private; a library file or a plain name (m) becomes -lNAME in Libs.private.

include(CMakePackageConfigHelpers)

install(TARGETS tsgflow_static tsgflow_shared tsgflow_plot_static tsgflow_plot_shared
        EXPORT tsgflowTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS tsgflow RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
file(GLOB TSG_PUBLIC_HEADERS ${PROJECT_SOURCE_DIR}/include/*.h)
install(FILES ${TSG_PUBLIC_HEADERS} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT tsgflowTargets NAMESPACE tsgflow:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tsgflow)

# Private dependencies of @p target: pkg-config modules (with their prefixes) and -l flags.
function(tsg_private_deps target out_modules out_prefixes out_libs)
  get_target_property(libs ${target} LINK_LIBRARIES)
  set(modules "")
  set(prefixes "")
  set(flags "")
  foreach(l IN LISTS libs)
    if(l MATCHES "^PkgConfig::(.+)$")
      set(prefix ${CMAKE_MATCH_1})
      get_property(module GLOBAL PROPERTY TSG_PC_MODULE_${prefix})
      if(NOT module)
        set(module ${${prefix}_MODULE_NAME})
      endif()
      if(NOT module)
        message(FATAL_ERROR "tsg_private_deps: no pkg-config module known for ${l}")
      endif()
      list(APPEND modules ${module})
      list(APPEND prefixes ${prefix})
    elseif(TARGET ${l})
      # a target of this project (tsgflow_static under the plot library): its own package
    elseif(IS_ABSOLUTE "${l}")
      get_filename_component(name "${l}" NAME_WE)
      string(REGEX REPLACE "^lib" "" name "${name}")
      list(APPEND flags "-l${name}")
    elseif(l MATCHES "^-")
      list(APPEND flags "${l}")
    elseif(l)
      list(APPEND flags "-l${l}")
    endif()
  endforeach()
  list(REMOVE_DUPLICATES modules)
  list(REMOVE_DUPLICATES prefixes)
  list(REMOVE_DUPLICATES flags)
  set(${out_modules} "${modules}" PARENT_SCOPE)
  set(${out_prefixes} "${prefixes}" PARENT_SCOPE)
  set(${out_libs} "${flags}" PARENT_SCOPE)
endfunction()

function(tsg_write_package_files)
  tsg_private_deps(tsgflow_static core_modules core_prefixes core_libs)
  tsg_private_deps(tsgflow_plot_static plot_modules plot_prefixes plot_libs)
  # tsgflowConfig.cmake: the dependencies' imported targets, then the exported targets
  set(TSG_FIND_DEPENDENCIES "")
  set(all_prefixes ${core_prefixes} ${plot_prefixes})
  set(all_modules ${core_modules} ${plot_modules})
  list(LENGTH all_prefixes n)
  if(n GREATER 0)
    math(EXPR last "${n}-1")
    foreach(k RANGE ${last})
      list(GET all_prefixes ${k} prefix)
      list(GET all_modules ${k} module)
      string(APPEND TSG_FIND_DEPENDENCIES
             "if(NOT TARGET PkgConfig::${prefix})\n"
             "  pkg_check_modules(${prefix} REQUIRED IMPORTED_TARGET ${module})\n"
             "endif()\n")
    endforeach()
  endif()
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/tsgflowConfig.cmake.in
    ${PROJECT_BINARY_DIR}/tsgflowConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tsgflow)
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/tsgflowConfigVersion.cmake
    VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/tsgflowConfig.cmake ${PROJECT_BINARY_DIR}/tsgflowConfigVersion.cmake
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/tsgflow)
  # pkg-config files, relocatable: the prefix relative to where the .pc file is installed
  file(RELATIVE_PATH TSG_PC_TO_PREFIX "/prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig" "/prefix")
  list(JOIN core_modules " " TSG_PC_REQUIRES_PRIVATE)
  list(JOIN core_libs " " TSG_PC_LIBS_PRIVATE)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/tsgflow.pc.in ${PROJECT_BINARY_DIR}/tsgflow.pc @ONLY)
  list(JOIN plot_modules " " TSG_PC_REQUIRES_PRIVATE)
  list(JOIN plot_libs " " TSG_PC_LIBS_PRIVATE)
  configure_file(${PROJECT_SOURCE_DIR}/cmake/tsgflow-plot.pc.in ${PROJECT_BINARY_DIR}/tsgflow-plot.pc @ONLY)
  install(FILES ${PROJECT_BINARY_DIR}/tsgflow.pc ${PROJECT_BINARY_DIR}/tsgflow-plot.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
endfunction()

cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL tsg_write_package_files)
