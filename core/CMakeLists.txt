# The library in seven layers, one folder and one static library each, each
# linked only to the layers below it:
#
#   reference -> fixed -> rtl -> plan -> asset -> frame -> report
#
# A layer's include directory is its own folder, and it reaches the headers of
# another layer only through a target_link_libraries() below: a header of a
# higher layer included from a lower one is not on the include path, so the
# build fails. Each layer links only the libraries it uses.

# lobefx_layer(NAME [DEPENDS layer...] SOURCES src...)
function(lobefx_layer name)
  cmake_parse_arguments(L "" "" "DEPENDS;SOURCES" ${ARGN})
  add_library(lobefx_${name} ${L_SOURCES})
  target_include_directories(lobefx_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/${name})
  foreach(dep IN LISTS L_DEPENDS)
    target_link_libraries(lobefx_${name} PUBLIC lobefx_${dep})
  endforeach()
endfunction()

# The double reference: models, normalisation, the paper's procedures; and
# the checked file output every layer writes its files through, and the
# removal of directories a killed process left.
lobefx_layer(reference SOURCES
  reference/domain.cpp
  reference/output_file.cpp
  reference/stale_dirs.cpp
  reference/models.cpp
  reference/normalisation.cpp
  reference/paper.cpp
  reference/scale_fit.cpp)
target_link_libraries(lobefx_reference PRIVATE Boost::headers PUBLIC Threads::Threads)

# The fixed-point unit: arithmetic, configuration, tables, the bit-accurate
# model (spec, batch and AVX2 paths, the stage outputs of a batch), the
# directed vectors at its edges, its error analysis, the table peer.
lobefx_layer(fixed DEPENDS reference SOURCES
  fixed/unit_kind.cpp
  fixed/kind_fmod.cpp
  fixed/kind_blinn.cpp
  fixed/kind_lut.cpp
  fixed/unit_config.cpp
  fixed/pipeline_config.cpp
  fixed/datapath_shape.cpp
  fixed/tables.cpp
  fixed/unit_model.cpp
  fixed/unit_batch.cpp
  fixed/unit_avx2.cpp
  fixed/stage_outputs.cpp
  fixed/q_codes.cpp
  fixed/edge_points.cpp
  fixed/edge_vectors.cpp
  fixed/edge_limits.cpp
  fixed/corner_vectors.cpp
  fixed/quant_error.cpp
  fixed/error_bound.cpp
  fixed/peer_lut.cpp)
target_link_libraries(lobefx_fixed PRIVATE PkgConfig::MPFR)

# The RTL side: the generated package and tables, the named configurations,
# the cost model.
lobefx_layer(rtl DEPENDS fixed SOURCES
  rtl/named_configs.cpp
  rtl/hdl_files.cpp
  rtl/rtl_emit.cpp
  rtl/cost_model.cpp
  rtl/area_model.cpp
  rtl/timing_model.cpp
  rtl/timing_closure.cpp)
target_compile_definitions(lobefx_rtl PRIVATE LOBEFX_HDL_DIR_DEFAULT="${PROJECT_SOURCE_DIR}/hdl")
# The osu018 model's fit constants, generated from the calibration files in
# the tree: the block fits (fit.py of cal.csv) and the per-kind area factors
# (fit_units.py's area_factors.csv).
set(LOBEFX_CALIBRATION_DIR ${PROJECT_SOURCE_DIR}/sim/synth/calibration)
set(_fit_header ${CMAKE_CURRENT_BINARY_DIR}/generated/osu018_fit.hpp)
add_custom_command(OUTPUT ${_fit_header}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/generated
  COMMAND ${Python3_EXECUTABLE} ${LOBEFX_CALIBRATION_DIR}/constants.py ${_fit_header}
          ${LOBEFX_CALIBRATION_DIR}/cal.csv ${LOBEFX_CALIBRATION_DIR}/area_factors.csv
  DEPENDS ${LOBEFX_CALIBRATION_DIR}/constants.py ${LOBEFX_CALIBRATION_DIR}/fit.py
          ${LOBEFX_CALIBRATION_DIR}/cal.csv ${LOBEFX_CALIBRATION_DIR}/area_factors.csv
  COMMENT "osu018 fit constants from sim/synth/calibration"
  VERBATIM)
target_sources(lobefx_rtl PRIVATE ${_fit_header})
target_include_directories(lobefx_rtl PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)

# Plans: scene files and the planner.
lobefx_layer(plan DEPENDS rtl SOURCES
  plan/scene.cpp
  plan/plan.cpp
  plan/kind_plan.cpp
  plan/width_search.cpp)
target_link_libraries(lobefx_plan PRIVATE tomlplusplus::tomlplusplus)

# 3D assets through Assimp: loading, the materials as a scene's, their
# textures (stb_image), the scene an import writes.
lobefx_layer(asset DEPENDS plan SOURCES
  asset/asset_load.cpp
  asset/import_guard.cpp
  asset/gltf_json.cpp
  asset/texture_image.cpp
  asset/material_map.cpp
  asset/import_scene.cpp)
target_link_libraries(lobefx_asset PRIVATE assimp::assimp PkgConfig::STB PUBLIC nlohmann_json::nlohmann_json)

# The frame from an asset: camera and lights, primary rays (Embree), the
# frame's (N, H, material, n) evaluations.
lobefx_layer(frame DEPENDS asset SOURCES
  frame/frame_view.cpp
  frame/frame_trace.cpp
  frame/frame_build.cpp)
target_link_libraries(lobefx_frame PRIVATE embree)

# Reports: stability, error against run time, pictures.
lobefx_layer(report DEPENDS frame SOURCES
  report/stability.cpp
  report/error_runtime.cpp
  report/replan.cpp
  report/hardware_front.cpp
  report/png_image.cpp
  report/pixel_font.cpp
  report/sphere_render.cpp
  report/sphere_frame.cpp
  report/frame_eval.cpp
  report/frame_picture.cpp)
target_link_libraries(lobefx_report PRIVATE PNG::PNG nlohmann_json::nlohmann_json)

set(LOBEFX_CORE_LAYERS reference fixed rtl plan asset frame report PARENT_SCOPE)

# Everything, for the command line and the tests that span the chain.
add_library(lobefx_core INTERFACE)
target_link_libraries(lobefx_core INTERFACE lobefx_report)
