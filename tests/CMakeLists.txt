include(GoogleTest)

if(LOBEFX_FUZZ)
  add_subdirectory(fuzz)
endif()

# lobefx_test(NAME LINK lib... [LABEL label] [SLOW filter] [TIMEOUT s] [REQUIRES fixture])
# One GoogleTest executable NAME from NAME.cpp, linked to the library it tests
# (a core layer, lobefx_cli, lobefx_cosim ...): a suite sees only the headers
# of that library and the layers below it. Each TEST is a CTest test, with
# LABEL if given; the tests matching the GoogleTest filter SLOW are
# registered apart with the label `slow` (kept out of the sanitizer run).
# REQUIRES: a CTest fixture every test of the suite runs after.
function(lobefx_test name)
  cmake_parse_arguments(T "" "LABEL;SLOW;TIMEOUT;REQUIRES" "LINK" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LINK} GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE LOBEFX_SCENE_DIR="${PROJECT_SOURCE_DIR}/sim/scenes")
  set(props)
  if(T_LABEL)
    list(APPEND props LABELS ${T_LABEL})
  endif()
  if(T_TIMEOUT)
    list(APPEND props TIMEOUT ${T_TIMEOUT})
  endif()
  if(T_REQUIRES)
    list(APPEND props FIXTURES_REQUIRED ${T_REQUIRES})
  endif()
  if(T_SLOW)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_SLOW}" PROPERTIES ${props})
    # (one label only: gtest_discover_tests passes a list on unquoted)
    set(slow_props LABELS slow)
    if(T_TIMEOUT)
      list(APPEND slow_props TIMEOUT ${T_TIMEOUT})
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_SLOW}" PROPERTIES ${slow_props})
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ${props})
  endif()
endfunction()

# core/reference
lobefx_test(test_models LINK lobefx_reference)
lobefx_test(test_normalisation LINK lobefx_reference)
lobefx_test(test_paper LINK lobefx_reference)
lobefx_test(test_scale_fit LINK lobefx_reference)
lobefx_test(test_reference_mpfr LINK lobefx_reference PkgConfig::MPFR gmp)

# core/fixed
lobefx_test(test_fixed_point LINK lobefx_fixed systemc)
# Debian's libsystemc is built as C++17; its API-version symbol must match.
target_compile_definitions(test_fixed_point PRIVATE SC_CPLUSPLUS=201703L)
lobefx_test(test_datapath_shape LINK lobefx_fixed)
lobefx_test(test_tables LINK lobefx_fixed)
lobefx_test(test_unit_model LINK lobefx_rtl)
lobefx_test(test_quant LINK lobefx_fixed SLOW "QuantSlow.*")
lobefx_test(test_peer_lut LINK lobefx_fixed)

# core/rtl
lobefx_test(test_rtl_emit LINK lobefx_rtl)
lobefx_test(test_cost_model LINK lobefx_rtl)
lobefx_test(test_timing_model LINK lobefx_rtl)

# core/plan
lobefx_test(test_scene LINK lobefx_plan)
lobefx_test(test_plan LINK lobefx_plan)

# core/report
lobefx_test(test_stability LINK lobefx_report)
lobefx_test(test_sphere_render LINK lobefx_report PNG::PNG)

# sim/cli
lobefx_test(test_cli_reference LINK lobefx_cli)
lobefx_test(test_cli_quant LINK lobefx_cli)
lobefx_test(test_cli_plan LINK lobefx_cli)
lobefx_test(test_cli_cosim LINK lobefx_cli REQUIRES vl_named)
lobefx_test(test_run LINK lobefx_cli)
# run as a process too, to be sent SIGINT
target_compile_definitions(test_run PRIVATE LOBEFX_BIN="$<TARGET_FILE:lobefx>")
add_dependencies(test_run lobefx)

# The emitted RTL of every named configuration and example plan: Verilator
# lint; Yosys synth of the named ones (the default unit's is slow: ~80 s).
lobefx_test(test_rtl_lint LINK lobefx_cli LABEL rtl SLOW "*RtlOfNamed*config_default*" TIMEOUT 1800)
target_compile_definitions(test_rtl_lint PRIVATE
  LOBEFX_YOSYS_SYNTH_SH="${PROJECT_SOURCE_DIR}/sim/synth/yosys_synth.sh")

# sim/cosim: co-simulation of the verilated RTL (the narrow sweep with
# every material is slow); units verilated at run time (the first run of a
# plan builds it).
# The named configurations are verilated at run time on first use; a fixture
# builds them once (in parallel tests they would be built twice).
add_test(NAME vl_cache_named_configs COMMAND test_cosim --gtest_filter=NamedUnits.*)
set_tests_properties(vl_cache_named_configs PROPERTIES LABELS rtl TIMEOUT 1800 FIXTURES_SETUP vl_named)
lobefx_test(test_cosim LINK lobefx_cosim LABEL rtl SLOW "*Slow*" REQUIRES vl_named)
lobefx_test(test_runtime_verilate LINK lobefx_cosim LABEL rtl TIMEOUT 900 REQUIRES vl_named)
# Units cut deeper than their natural depth, verilated at run time.
lobefx_test(test_pipeline LINK lobefx_cosim LABEL rtl TIMEOUT 900)

# sim/synth: the cost model against Yosys (nextpnr-ice40 on narrow, about
# 20 s); the synth_ice40 of minimal (about 40 s on the shared machine) is slow.
lobefx_test(test_synth LINK lobefx_cli LABEL rtl SLOW "SynthPnr.Minimal*" TIMEOUT 600)
# The standard-cell flow (Yosys onto osu018/osu035, OpenSTA) on narrow (about
# 5 s a mapping) and the glossy plan (about 20 s); every named configuration
# and example plan on osu018 is slow (about 3 CPU minutes; the default unit
# alone 45 s to 2 min wall, with the machine's load).
lobefx_test(test_asic_flow LINK lobefx_cli LABEL rtl SLOW "*AsicEveryUnit*" TIMEOUT 900)
# Units pipelined to a clock, through the standard-cell flow (narrow about
# 10 s a mapping, the glossy plan about 25 s; minimal, about 45 s, is slow).
lobefx_test(test_pipeline_sta LINK lobefx_cli LABEL rtl SLOW "*Minimal*" TIMEOUT 900)

# The layers' link graph keeps includes downward: a source linked to
# lobefx_fixed that includes a report header does not compile. The target is
# left out of the build; the test builds it and expects the missing header.
add_library(layering_fixed_includes_report OBJECT EXCLUDE_FROM_ALL layering/fixed_includes_report.cpp)
target_link_libraries(layering_fixed_includes_report PRIVATE lobefx_fixed)
add_test(NAME layering_wrong_way_include_fails
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_fixed_includes_report)
set_tests_properties(layering_wrong_way_include_fails PROPERTIES
  PASS_REGULAR_EXPRESSION "error_runtime.hpp: No such file")
