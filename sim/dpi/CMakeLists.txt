# liblobefx_dpi.so: the golden model with a C ABI (lobefx_dpi.h) for DPI-C
# (lobefx_dpi_pkg.sv). The layers it links go into a shared object, so they
# are built position-independent; only the lobefx_dpi_* symbols are exported.
set_target_properties(lobefx_reference lobefx_fixed lobefx_rtl lobefx_plan PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_library(lobefx_dpi SHARED lobefx_dpi.cpp)
target_include_directories(lobefx_dpi PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_dpi PRIVATE lobefx_plan)
target_link_options(lobefx_dpi PRIVATE -Wl,--exclude-libs,ALL -Wl,--no-undefined)
