configure_file(include/sphtask/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/sphtask/version.hpp @ONLY)

add_library(sphtask_engine STATIC
  src/engine.cpp
  src/parameters.cpp
  src/particle_setup.cpp
  src/snapshot.cpp
  src/thread_allowance.cpp)
add_library(sphtask::engine ALIAS sphtask_engine)
target_include_directories(sphtask_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_link_libraries(sphtask_engine PRIVATE sphtask_flags sphtask_tasks sphtask_io fmt::fmt TBB::tbb)
