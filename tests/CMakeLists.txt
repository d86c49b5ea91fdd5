include(GoogleTest)

# Every test program's main: a private TMPDIR per process (private_tmpdir_main.cpp).
add_library(lobefx_test_main STATIC private_tmpdir_main.cpp)
target_link_libraries(lobefx_test_main PUBLIC GTest::gtest)

if(LOBEFX_FUZZ)
  add_subdirectory(fuzz)
endif()

# lobefx_test(NAME LINK lib... [LABEL label] [SLOW filter] [SWEEP filter] [TIMEOUT s] [REQUIRES fixture])
# One GoogleTest executable NAME from NAME.cpp, linked to the library it tests
# (a core layer, lobefx_cli, lobefx_cosim ...): a suite sees only the headers
# of that library and the layers below it. Each TEST is a CTest test, with
# LABEL if given; the tests matching the GoogleTest filter SLOW are
# registered apart with the label `slow` (kept out of the sanitizer run);
# those matching SWEEP (positive patterns only) with the label `sweep`: runs
# of tens of minutes each, kept out of `bootstrap.sh test` and run on their
# own (`ctest -L sweep`).
# REQUIRES: a CTest fixture every test of the suite runs after.
function(lobefx_test name)
  cmake_parse_arguments(T "" "LABEL;SLOW;SWEEP;TIMEOUT;REQUIRES" "LINK" ${ARGN})
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${T_LINK} lobefx_test_main)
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
    set(apart ${T_SLOW})
    set(slow_filter ${T_SLOW})
    if(T_SWEEP)
      string(APPEND apart ":${T_SWEEP}")
      string(APPEND slow_filter "-${T_SWEEP}")
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${apart}" PROPERTIES ${props})
    # (one label only: gtest_discover_tests passes a list on unquoted)
    set(slow_props LABELS slow)
    if(T_TIMEOUT)
      list(APPEND slow_props TIMEOUT ${T_TIMEOUT})
    endif()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${slow_filter}" PROPERTIES ${slow_props})
    if(T_SWEEP)
      set(sweep_props LABELS sweep)
      if(T_TIMEOUT)
        list(APPEND sweep_props TIMEOUT ${T_TIMEOUT})
      endif()
      gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_SWEEP}" PROPERTIES ${sweep_props})
    endif()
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
lobefx_test(test_output_file LINK lobefx_reference)  # the checked writer of every file

# core/fixed
lobefx_test(test_fixed_point LINK lobefx_fixed systemc)
# Debian's libsystemc is built as C++17; its API-version symbol must match.
target_compile_definitions(test_fixed_point PRIVATE SC_CPLUSPLUS=201703L)
lobefx_test(test_datapath_shape LINK lobefx_fixed)
lobefx_test(test_tables LINK lobefx_fixed)
lobefx_test(test_unit_model LINK lobefx_plan)  # the example scenes' plans
lobefx_test(test_blinn LINK lobefx_plan)
lobefx_test(test_unit_batch_blinn LINK lobefx_plan)  # the Blinn scene's plan
lobefx_test(test_unit_batch_lut LINK lobefx_plan)  # the lut scene's plan
lobefx_test(test_lut_unit LINK lobefx_plan)
lobefx_test(test_quant LINK lobefx_fixed SLOW "QuantSlow.*")
lobefx_test(test_error_bound LINK lobefx_plan)  # the example scenes' plans
lobefx_test(test_peer_lut LINK lobefx_fixed)
lobefx_test(test_stage_outputs LINK lobefx_plan)  # the example scenes' plans
lobefx_test(test_edge_vectors LINK lobefx_plan)

# core/rtl
lobefx_test(test_rtl_emit LINK lobefx_rtl)
lobefx_test(test_cost_model LINK lobefx_rtl)
# The model against the flow: narrow and minimal at three depths (a minute or
# two); every other configuration and example plan at the natural depth (and
# the built-in plan at 200 MHz) is slow: a minute or more a mapping.
lobefx_test(test_timing_model LINK lobefx_cli LABEL rtl SLOW "EveryUnit/*" TIMEOUT 3600)
# Timing closure against a stand-in flow (the model with slower stages): fast.
lobefx_test(test_timing_closure LINK lobefx_rtl)
# The osu018 model's constants against the calibration's fits (fit.py, fast);
# fit_units.py's refit of the area factors runs `lobefx plan` on 21 units (slow).
lobefx_test(test_calibration_constants LINK lobefx_rtl nlohmann_json::nlohmann_json
            SLOW "CalibrationConstantsSlow.*" TIMEOUT 600)
target_compile_definitions(test_calibration_constants PRIVATE
  LOBEFX_CALIBRATION_DIR="${PROJECT_SOURCE_DIR}/sim/synth/calibration" LOBEFX_PYTHON="${Python3_EXECUTABLE}"
  LOBEFX_BIN="$<TARGET_FILE:lobefx>")
add_dependencies(test_calibration_constants lobefx)

# core/plan
lobefx_test(test_scene LINK lobefx_plan)
lobefx_test(test_scene_asset LINK lobefx_plan)
lobefx_test(test_plan LINK lobefx_plan SLOW "WithinTheLimitsSlow/*")
lobefx_test(test_unit_kind LINK lobefx_report)

# core/asset: imports of Debian's assimp-testmodels and of files the tests write
lobefx_test(test_asset_import LINK lobefx_asset PNG::PNG)

# core/frame: the frame's pixels, evaluations, lights and textures
lobefx_test(test_frame LINK lobefx_frame PNG::PNG)

# core/report
lobefx_test(test_stability LINK lobefx_report)
lobefx_test(test_sphere_render LINK lobefx_report PNG::PNG)
lobefx_test(test_frame_eval LINK lobefx_report)

# sim/cli
lobefx_test(test_cli_reference LINK lobefx_cli)
lobefx_test(test_cli_quant LINK lobefx_cli)
lobefx_test(test_cli_plan LINK lobefx_cli)
lobefx_test(test_cli_cosim LINK lobefx_cli REQUIRES vl_named)
lobefx_test(test_cli_merge LINK lobefx_cli SLOW "*Slow" REQUIRES vl_named)
lobefx_test(test_cli_vectors LINK lobefx_cli)
# cosim --coverage on every named configuration and example scene, closed,
# and run --coverage: each unit's coverage build is its own cache entry,
# verilated on first use, and Yosys's proofs of its constant bits take
# minutes (narrow) to tens of minutes (the others): narrow is slow, the rest
# a sweep.
lobefx_test(test_cli_coverage LINK lobefx_cli LABEL rtl SLOW "*CoverageClosed/narrow"
  SWEEP "*CoverageClosed/minimal:*CoverageClosed/default:*CoverageClosed/blinn:*CoverageClosed/extreme:*CoverageClosed/glossmap*:*CoverageClosed/glossy:*CoverageClosed/lut:*CoverageClosed/mixed:*CoverageClosed/tuned:*CoverageRunSlow*"
  TIMEOUT 3600)
lobefx_test(test_dpi LINK lobefx_dpi lobefx_rtl)
# cosim --rtl: a user's copy of hdl/ verilated at run time (the first run builds it)
lobefx_test(test_cli_byo_rtl LINK lobefx_cli LABEL rtl SLOW "*Slow*" TIMEOUT 900 REQUIRES vl_named)
target_compile_definitions(test_cli_byo_rtl PRIVATE LOBEFX_HDL_SOURCE_DIR="${PROJECT_SOURCE_DIR}/hdl"
  LOBEFX_BIN="$<TARGET_FILE:lobefx>")  # run as a process too: its stdout apart from its stderr
add_dependencies(test_cli_byo_rtl lobefx)
# The Slurm array script run as Slurm runs it: four tasks merged equal the whole run.
add_test(NAME campaign_slurm_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_array_test.sh $<TARGET_FILE:lobefx>
                 ${PROJECT_SOURCE_DIR}/sim/campaign/cosim_array.sbatch ${CMAKE_CURRENT_BINARY_DIR}/slurm_array)
set_tests_properties(campaign_slurm_array PROPERTIES LABELS rtl FIXTURES_REQUIRED vl_named)
# The same script on a real Slurm (22.05): a one-node cluster on this machine
# with its own munged, made and torn down by the test, README's two sbatch
# lines as written (slow: daemons and sbatch --wait's polling, 10-20 s).
add_test(NAME campaign_slurm_cluster
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/slurm_cluster_test.sh $<TARGET_FILE:lobefx>
                 ${PROJECT_SOURCE_DIR}/sim/campaign/cosim_array.sbatch ${CMAKE_CURRENT_BINARY_DIR}/slurm_cluster)
set_tests_properties(campaign_slurm_cluster PROPERTIES LABELS slow FIXTURES_REQUIRED vl_named TIMEOUT 300)
# doc/verification.md's GNU parallel campaign line, run as written (9 blocks in 8 shards), merged equal the whole run.
add_test(NAME campaign_gnu_parallel
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/gnu_parallel_test.sh $<TARGET_FILE:lobefx>
                 ${PROJECT_SOURCE_DIR}/doc/verification.md ${CMAKE_CURRENT_BINARY_DIR}/gnu_parallel 2107152)
set_tests_properties(campaign_gnu_parallel PROPERTIES LABELS rtl FIXTURES_REQUIRED vl_named)
lobefx_test(test_run LINK lobefx_cli)
lobefx_test(test_cli_import LINK lobefx_cli)
# run on an asset's frame: the example asset scene's unit is the one its
# cosim_scene test verilates; run ASSET verilates one of its own (slow).
lobefx_test(test_run_asset LINK lobefx_cli LABEL rtl SLOW "RunAssetSlow.*" TIMEOUT 900 REQUIRES vl_asset-clearcoat)
# The hardware front and the recommendation (the plan command in-process).
lobefx_test(test_hardware_front LINK lobefx_cli)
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
# Coverage (sim/cosim/coverage.hpp): its records, waivers and summary; a
# bit held constant by the vectors on narrow's coverage unit is a hole
# (slow: that unit's coverage build and Yosys's proofs).
lobefx_test(test_coverage LINK lobefx_cosim LABEL rtl SLOW "CoverageNarrow.*" TIMEOUT 3600)
# Units cut deeper than their natural depth, verilated at run time (the
# default unit planned for 250 MHz, a minute or more to verilate, is slow).
lobefx_test(test_pipeline LINK lobefx_cosim LABEL rtl SLOW "*Default*" TIMEOUT 900)
# Campaigns: the random vectors in blocks, shards that add up to the whole run.
lobefx_test(test_cosim_campaign LINK lobefx_cosim LABEL rtl REQUIRES vl_named)
# The Blinn unit (lobe = blinn), verilated at run time.
# The Blinn scene planned for two clocks verilates two deep units (2.5 min): slow.
lobefx_test(test_blinn_cosim LINK lobefx_cosim LABEL rtl SLOW "*ScenePlannedFor150And250*" TIMEOUT 1200)
# The lut unit (lobe = lut), verilated at run time.
lobefx_test(test_lut_cosim LINK lobefx_cli LABEL rtl TIMEOUT 1200)

# sim/synth: the cost model against Yosys (nextpnr-ice40 on narrow, about
# 20 s); the synth_ice40 of minimal (about 40 s on the shared machine) is slow.
lobefx_test(test_synth LINK lobefx_cli LABEL rtl SLOW "SynthPnr.Minimal*:SynthPnr.NarrowPlannedTo50MHz*" TIMEOUT 600)
# Yosys proofs of pipelined units (sim/synth/equiv.hpp)
lobefx_test(test_equiv LINK lobefx_cli LABEL rtl SLOW "Equiv.Narrow*:Equiv.FailsOnAOneOperatorChange" TIMEOUT 1800)
# The standard-cell flow (Yosys onto osu018/osu035, OpenSTA) on narrow (about
# 5 s a mapping), the glossy plan (about 20 s), the lut and Blinn scenes (10
# and 25 s); every named configuration and example plan on osu018 is slow
# (about 3 CPU minutes; the default unit alone 45 s to 2 min wall, with the
# machine's load).
lobefx_test(test_asic_flow LINK lobefx_cli LABEL rtl SLOW "*AsicEveryUnit*" TIMEOUT 900)
# synth's timing closure: narrow met at once (one mapping, about 10 s); narrow
# at 200 MHz, missed and re-cut (three mappings), is slow.
lobefx_test(test_synth_closure LINK lobefx_cli LABEL rtl SLOW "SynthClosureSlow.*" TIMEOUT 900)
# What the gate-level and power flows read of a liberty file and a mapped netlist.
lobefx_test(test_synth_readers LINK lobefx_synth)
# The gate-level and power tests share one mapping of narrow (a fixture,
# about 3 s; a test maps the unit itself when the fixture's RTL is not the
# one it emits).
add_test(NAME gate_narrow_mapping
         COMMAND lobefx synth --config narrow --target asic-osu018 --out ${CMAKE_CURRENT_BINARY_DIR}/gate_narrow)
set_tests_properties(gate_narrow_mapping PROPERTIES LABELS rtl TIMEOUT 600 FIXTURES_SETUP gate_narrow)
# The mapped netlist simulated against the model (Icarus on narrow: a few
# seconds a test); Verilator's build (minutes), the larger units and the
# pipelined ones are slow.
lobefx_test(test_gate_level LINK lobefx_cli LABEL rtl SLOW "GateLevelSlow.*" TIMEOUT 3600 REQUIRES gate_narrow)
# The power figures held to physics: the clock, quiet streams (one vector
# held, one outside the lobe) against random vectors, no toggles at all, a
# register bank's switched capacitance from the liberty by hand.
lobefx_test(test_power LINK lobefx_cli LABEL rtl SLOW "PowerSlow.*" TIMEOUT 3600 REQUIRES gate_narrow)
foreach(t test_gate_level test_power)
  target_compile_definitions(${t} PRIVATE LOBEFX_GATE_NARROW_DIR="${CMAKE_CURRENT_BINARY_DIR}/gate_narrow")
endforeach()
# Units pipelined to a clock, through the standard-cell flow (narrow about
# 10 s a mapping, the glossy plan about 25 s; minimal, about 45 s, and the
# default unit at 250 MHz, minutes, and the Blinn scene's plan, 90 s, are slow).
lobefx_test(test_pipeline_sta LINK lobefx_cli LABEL rtl SLOW "*Minimal*:*Default*:*BlinnScenePlan*" TIMEOUT 2400)

# The layers' link graph keeps includes downward: a source linked to a
# layer that includes a header of a layer above it does not compile. The
# targets are left out of the build; each test builds one and expects the
# missing header: lobefx_fixed including a report header, lobefx_asset a
# frame one (Assimp's layer below Embree's).
foreach(_case "wrong_way_include_fails;fixed_includes_report;fixed;error_runtime.hpp"
              "asset_below_frame_fails;asset_includes_frame;asset;frame_build.hpp")
  list(GET _case 0 _test)
  list(GET _case 1 _src)
  list(GET _case 2 _layer)
  list(GET _case 3 _header)
  add_library(layering_${_src} OBJECT EXCLUDE_FROM_ALL layering/${_src}.cpp)
  target_link_libraries(layering_${_src} PRIVATE lobefx_${_layer})
  add_test(NAME layering_${_test} COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target layering_${_src})
  set_tests_properties(layering_${_test} PROPERTIES PASS_REGULAR_EXPRESSION "${_header}: No such file")
endforeach()

# sim/tb/lobefx_tb.sv, the self-checking SystemVerilog bench, on golden
# vectors (lobefx vectors) under Icarus Verilog and Verilator: the named
# configurations and a scene plan pass, every rounding changed fails. Each
# Verilator build of the bench takes 20-60 s: all but narrow's are slow.
find_program(LOBEFX_IVERILOG iverilog)
find_program(LOBEFX_VERILATOR_BIN verilator REQUIRED)

# The command line as a hostile user meets it (full disks, closed streams,
# signals, empty and odd paths): one CTest a case, each a shell script run
# against the binary (the narrow unit's cosim needs the named units).
lobefx_test(test_cli_hostile LINK lobefx_cli REQUIRES vl_named TIMEOUT 300)
target_compile_definitions(test_cli_hostile PRIVATE LOBEFX_BIN="$<TARGET_FILE:lobefx>"
                           LOBEFX_VERILATOR="${LOBEFX_VERILATOR_BIN}")
add_dependencies(test_cli_hostile lobefx)
if(LOBEFX_IVERILOG)
  # name=the unit's flags (spaces between them)
  set(_tb_units "default=--config default" "narrow=--config narrow" "minimal=--config minimal"
      "scene_glossy=${PROJECT_SOURCE_DIR}/sim/scenes/glossy.toml")
  foreach(_u IN LISTS _tb_units)
    string(FIND "${_u}" "=" _eq)
    string(SUBSTRING "${_u}" 0 ${_eq} _name)
    math(EXPR _eq "${_eq} + 1")
    string(SUBSTRING "${_u}" ${_eq} -1 _flags)
    string(REPLACE " " ";" _flags "${_flags}")
    foreach(_sim icarus verilator)
      set(_tool ${LOBEFX_IVERILOG})
      if(_sim STREQUAL verilator)
        set(_tool ${LOBEFX_VERILATOR_BIN})
      endif()
      add_test(NAME tb_${_sim}_${_name}
               COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tb_sim_test.sh $<TARGET_FILE:lobefx>
                       ${PROJECT_SOURCE_DIR}/sim/tb/lobefx_tb.sv ${_sim} ${_tool}
                       ${CMAKE_CURRENT_BINARY_DIR}/tb/${_sim}_${_name} pass ${_flags})
      set(_label rtl)
      if(_sim STREQUAL verilator AND NOT _name STREQUAL narrow)
        set(_label slow)
      endif()
      set_tests_properties(tb_${_sim}_${_name} PROPERTIES LABELS ${_label} TIMEOUT 600)
    endforeach()
  endforeach()
  add_test(NAME tb_icarus_changed_rounding_caught
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tb_sim_test.sh $<TARGET_FILE:lobefx>
                   ${PROJECT_SOURCE_DIR}/sim/tb/lobefx_tb.sv icarus ${LOBEFX_IVERILOG}
                   ${CMAKE_CURRENT_BINARY_DIR}/tb/icarus_changed fail --config narrow)
  add_test(NAME tb_verilator_changed_rounding_caught
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tb_sim_test.sh $<TARGET_FILE:lobefx>
                   ${PROJECT_SOURCE_DIR}/sim/tb/lobefx_tb.sv verilator ${LOBEFX_VERILATOR_BIN}
                   ${CMAKE_CURRENT_BINARY_DIR}/tb/verilator_changed fail --config narrow)
  set_tests_properties(tb_icarus_changed_rounding_caught PROPERTIES LABELS rtl TIMEOUT 600)
  set_tests_properties(tb_verilator_changed_rounding_caught PROPERTIES LABELS slow TIMEOUT 600)
endif()

# The DPI-C golden model (sim/dpi): its bench under Verilator, the RTL of
# narrow and of the glossmap plan (per-pixel n) against it, and narrow with
# every rounding changed (caught). Each Verilator build takes 20-40 s: all but
# narrow's are slow.
foreach(_dpi "narrow;pass;narrow" "glossmap;pass;${PROJECT_SOURCE_DIR}/sim/scenes/glossmap.toml"
        "changed_rounding_caught;fail;narrow")
  list(GET _dpi 0 _name)
  list(GET _dpi 1 _expect)
  list(GET _dpi 2 _unit)
  add_test(NAME dpi_verilator_${_name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/dpi_test.sh $<TARGET_FILE:lobefx> ${LOBEFX_VERILATOR_BIN}
                   $<TARGET_FILE:lobefx_dpi> ${PROJECT_SOURCE_DIR}/sim/dpi ${CMAKE_CURRENT_BINARY_DIR}/dpi/${_name}
                   ${_expect} ${_unit})
  set_tests_properties(dpi_verilator_${_name} PROPERTIES LABELS rtl TIMEOUT 600)
endforeach()
set_tests_properties(dpi_verilator_glossmap dpi_verilator_changed_rounding_caught PROPERTIES LABELS slow)
if(LOBEFX_SANITIZE)  # a sanitized liblobefx_dpi.so needs its runtime loaded first, not in a Verilator binary
  set_tests_properties(dpi_verilator_narrow dpi_verilator_changed_rounding_caught PROPERTIES LABELS slow)
endif()

# cmake --install and a consumer project built against the installed tree
# (find_package(lobefx CONFIG REQUIRED), lobefx::model).
set(_consumer_ld "")
if(LOBEFX_SANITIZE)
  set(_consumer_ld "-fsanitize=address,undefined")
endif()
add_test(NAME install_consumer_project
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${CMAKE_BINARY_DIR}
                 ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CURRENT_BINARY_DIR}/consumer "${_consumer_ld}")
set_tests_properties(install_consumer_project PROPERTIES TIMEOUT 300)

# doc/cli.md is generated from the binary's help (cmake --build build --target
# docs); it fails when the page differs from what the built lobefx prints.
add_test(NAME docs_cli_current
         COMMAND bash ${PROJECT_SOURCE_DIR}/doc/gen/cli.sh --check $<TARGET_FILE:lobefx> ${PROJECT_SOURCE_DIR}/doc/cli.md)
# Every package bootstrap.sh installs has its row, with its reason, in README's Dependencies table.
add_test(NAME docs_dependencies_listed
         COMMAND bash ${PROJECT_SOURCE_DIR}/doc/gen/deps_check.sh ${PROJECT_SOURCE_DIR}/bootstrap.sh ${PROJECT_SOURCE_DIR}/README.md)
