add_library(lobefx_core
  domain.cpp
  models.cpp
  normalisation.cpp
)
target_include_directories(lobefx_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lobefx_core PUBLIC Boost::headers Threads::Threads)
