# The RTL (hdl/) of every named configuration, verilated with its own prefix
# (Vlobefx_<name>), and the co-simulation harness around them.
#
# Per configuration NAME:
#   lobefx-emit --config NAME --out rtl/NAME   (package + .memh, C++ side)
#   verilator --cc --build ... -> vl_NAME/Vlobefx_NAME__ALL.a
#   tests: rtl_lint_NAME (verilator --lint-only -Wall), rtl_synth_NAME (yosys synth)

add_executable(lobefx-emit emit_main.cpp)
target_link_libraries(lobefx-emit PRIVATE lobefx_core CLI11::CLI11)

set(LOBEFX_HDL ${PROJECT_SOURCE_DIR}/hdl)
set(LOBEFX_HDL_SOURCES
  ${LOBEFX_HDL}/lobefx_round.sv
  ${LOBEFX_HDL}/lobefx_stage_q.sv
  ${LOBEFX_HDL}/lobefx_stage_angle.sv
  ${LOBEFX_HDL}/lobefx_stage_scale.sv
  ${LOBEFX_HDL}/lobefx_stage_cos.sv
  ${LOBEFX_HDL}/lobefx_stage_power.sv
  ${LOBEFX_HDL}/lobefx_stage_norm.sv
  ${LOBEFX_HDL}/lobefx_top.sv
)
set(LOBEFX_RTL_CONFIGS default narrow minimal)

# Verilated code is built by Verilator's own make (one job: the machine is
# shared), with its warnings off; under LOBEFX_SANITIZE it gets ASan but not
# UBSan: Verilator's trace emitters (verilated_trace.h) load 64-bit words from
# 4-byte aligned buffers by design.
set(_vl_cflags "-fPIC")
if(LOBEFX_SANITIZE)
  string(APPEND _vl_cflags " -fsanitize=address -fno-omit-frame-pointer")
endif()

set(_vl_archives)
set(_vl_targets)
foreach(cfg IN LISTS LOBEFX_RTL_CONFIGS)
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/rtl/${cfg})
  set(pkg ${gen}/lobefx_cfg_pkg.sv)
  add_custom_command(
    OUTPUT ${pkg} ${gen}/lobefx_r.memh ${gen}/lobefx_c.memh ${gen}/lobefx_mat.memh
    COMMAND lobefx-emit --config ${cfg} --out ${gen}
    DEPENDS lobefx-emit
    COMMENT "Generating the RTL package and tables of configuration ${cfg}"
    VERBATIM)
  set(mdir ${CMAKE_CURRENT_BINARY_DIR}/vl_${cfg})
  set(prefix Vlobefx_${cfg})
  set(archive ${mdir}/${prefix}__ALL.a)
  add_custom_command(
    OUTPUT ${archive} ${mdir}/${prefix}.h ${mdir}/${prefix}___024root.h
    COMMAND ${VERILATOR_BIN} --cc --build -j 1 --prefix ${prefix} --Mdir ${mdir}
            --top-module lobefx_top --trace-fst --x-assign unique --x-initial unique -O3
            -CFLAGS ${_vl_cflags} -MAKEFLAGS "OPT_FAST=-O2 OPT_SLOW=-O1 OPT_GLOBAL=-O2"
            ${pkg} ${LOBEFX_HDL_SOURCES}
    DEPENDS ${pkg} ${gen}/lobefx_r.memh ${gen}/lobefx_c.memh ${gen}/lobefx_mat.memh
            ${LOBEFX_HDL_SOURCES}
    COMMENT "Verilating configuration ${cfg} (${prefix})"
    VERBATIM)
  add_custom_target(lobefx_vl_${cfg} DEPENDS ${archive})
  list(APPEND _vl_archives ${archive})
  list(APPEND _vl_targets lobefx_vl_${cfg})
  set(LOBEFX_RTL_PKG_${cfg} ${pkg} PARENT_SCOPE)
  set(LOBEFX_RTL_PKG_${cfg} ${pkg})

  # Lint and synthesis of the configuration (CTest).
  add_test(NAME rtl_lint_${cfg}
    COMMAND ${VERILATOR_BIN} --lint-only -Wall --top-module lobefx_top ${pkg} ${LOBEFX_HDL_SOURCES})
  set_tests_properties(rtl_lint_${cfg} PROPERTIES LABELS rtl)
  add_test(NAME rtl_synth_${cfg}
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/yosys_synth.sh ${pkg} ${LOBEFX_HDL_SOURCES})
  if(cfg STREQUAL "default")
    # The largest design (about 80 s): the narrow and minimal syntheses run
    # the same check in the fast suite.
    set_tests_properties(rtl_synth_${cfg} PROPERTIES LABELS "rtl;slow" TIMEOUT 900)
  else()
    set_tests_properties(rtl_synth_${cfg} PROPERTIES LABELS rtl TIMEOUT 600)
  endif()
endforeach()

# The Verilator runtime, compiled once for all models (its own warnings off).
set(VL_INC ${VERILATOR_ROOT}/include)
set(_vl_runtime ${VL_INC}/verilated.cpp ${VL_INC}/verilated_threads.cpp ${VL_INC}/verilated_fst_c.cpp)
# Its FST writer (gtkwave's fstapi.c) stores to misaligned addresses, which
# UBSan rejects: under LOBEFX_SANITIZE the runtime keeps ASan but not UBSan.
if(LOBEFX_SANITIZE)
  set_source_files_properties(${_vl_runtime} PROPERTIES COMPILE_OPTIONS "-w;-fno-sanitize=undefined")
else()
  set_source_files_properties(${_vl_runtime} PROPERTIES COMPILE_OPTIONS "-w")
endif()

add_library(lobefx_cosim
  cosim.cpp
  cosim_default.cpp
  cosim_narrow.cpp
  cosim_minimal.cpp
  ${_vl_runtime}
)
add_dependencies(lobefx_cosim ${_vl_targets})
target_include_directories(lobefx_cosim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(lobefx_cosim SYSTEM PUBLIC ${VL_INC} ${VL_INC}/vltstd
  ${CMAKE_CURRENT_BINARY_DIR}/vl_default ${CMAKE_CURRENT_BINARY_DIR}/vl_narrow
  ${CMAKE_CURRENT_BINARY_DIR}/vl_minimal)
target_compile_definitions(lobefx_cosim PUBLIC VM_TRACE=1 VM_TRACE_FST=1 VM_TRACE_VCD=0 VM_COVERAGE=0 VM_SC=0)
find_package(ZLIB REQUIRED)
target_link_libraries(lobefx_cosim PUBLIC lobefx_core ${_vl_archives} ZLIB::ZLIB Threads::Threads)
