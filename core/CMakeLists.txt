add_library(lobefx_core
  domain.cpp
  models.cpp
  normalisation.cpp
  paper.cpp
  scene.cpp
  plan.cpp
  cost_model.cpp
  stability.cpp
  peer_lut.cpp
  error_runtime.cpp
  unit_config.cpp
  tables.cpp
  unit_model.cpp
  quant_error.cpp
  png_image.cpp
  sphere_render.cpp
  rtl_emit.cpp
)
target_include_directories(lobefx_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_core PUBLIC Boost::headers Threads::Threads PkgConfig::MPFR
  PRIVATE tomlplusplus::tomlplusplus)
target_link_libraries(lobefx_core PRIVATE PNG::PNG nlohmann_json::nlohmann_json)
