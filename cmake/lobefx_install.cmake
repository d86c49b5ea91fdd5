# cmake --install: the reference and model libraries (lobefx::reference,
# lobefx::model: core/reference and core/fixed), their headers in
# include/lobefx, and a CMake package (lib/cmake/lobefx) so that
#   find_package(lobefx CONFIG REQUIRED)
#   target_link_libraries(app PRIVATE lobefx::model)
# works; also the DPI-C model (lib/liblobefx_dpi.so, include/lobefx/lobefx_dpi.h,
# share/lobefx/dpi/*.sv) and the SystemVerilog bench (share/lobefx/tb).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# The layers name their folder in the source tree as their include path; the
# installed tree has one include/lobefx for both.
foreach(layer reference fixed)
  set_target_properties(lobefx_${layer} PROPERTIES INTERFACE_INCLUDE_DIRECTORIES
    "$<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/core/${layer}>;$<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/lobefx>")
  file(GLOB _headers ${PROJECT_SOURCE_DIR}/core/${layer}/*.hpp)
  install(FILES ${_headers} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lobefx)
endforeach()
set_target_properties(lobefx_fixed PROPERTIES EXPORT_NAME model)
set_target_properties(lobefx_reference PROPERTIES EXPORT_NAME reference)

install(TARGETS lobefx_reference lobefx_fixed EXPORT lobefxTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lobefx)
install(EXPORT lobefxTargets NAMESPACE lobefx:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lobefx)
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/lobefxConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/lobefxConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lobefx)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/lobefxConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/lobefxConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/lobefxConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/lobefx)

install(TARGETS lobefx_dpi LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES ${PROJECT_SOURCE_DIR}/sim/dpi/lobefx_dpi.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/lobefx)
install(FILES ${PROJECT_SOURCE_DIR}/sim/dpi/lobefx_dpi_pkg.sv ${PROJECT_SOURCE_DIR}/sim/dpi/lobefx_dpi_tb.sv
        DESTINATION ${CMAKE_INSTALL_DATADIR}/lobefx/dpi)
install(FILES ${PROJECT_SOURCE_DIR}/sim/tb/lobefx_tb.sv DESTINATION ${CMAKE_INSTALL_DATADIR}/lobefx/tb)
