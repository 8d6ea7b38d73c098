# libsphtask: the engine behind the public header, as one shared library. Its dependencies (oneTBB,
# HDF5, fmt, yaml-cpp and the tasks/ and io/ layers) are private: only the API symbols are exported,
# so a program that embeds it needs nothing but `find_package(sphtask)`.
include(GenerateExportHeader)
configure_file(include/sphtask/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/sphtask/version.hpp @ONLY)

add_library(sphtask_engine SHARED
  src/engine.cpp
  src/run.cpp
  src/run_files.cpp
  src/run_logs.cpp
  src/checkpoint.cpp
  src/communicator.cpp
  src/output_lock.cpp
  src/thread_check.cpp
  src/parameters.cpp
  src/particle_setup.cpp
  src/snapshot.cpp
  src/thread_allowance.cpp)
add_library(sphtask::sphtask ALIAS sphtask_engine)
generate_export_header(sphtask_engine BASE_NAME sphtask EXPORT_MACRO_NAME SPHTASK_API
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/include/sphtask/export.hpp)
set_target_properties(sphtask_engine PROPERTIES
  OUTPUT_NAME sphtask EXPORT_NAME sphtask
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR})
target_compile_features(sphtask_engine PUBLIC cxx_std_20)
target_include_directories(sphtask_engine PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(sphtask_engine PRIVATE sphtask_flags sphtask_tasks sphtask_io fmt::fmt TBB::tbb)

install(TARGETS sphtask_engine EXPORT sphtaskTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(FILES include/sphtask/engine.hpp include/sphtask/communicator.hpp
  ${CMAKE_CURRENT_BINARY_DIR}/include/sphtask/version.hpp
  ${CMAKE_CURRENT_BINARY_DIR}/include/sphtask/export.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/sphtask)
install(EXPORT sphtaskTargets NAMESPACE sphtask:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphtask)
include(CMakePackageConfigHelpers)
configure_package_config_file(${PROJECT_SOURCE_DIR}/engine/sphtaskConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/sphtaskConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphtask)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/sphtaskConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/sphtaskConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/sphtaskConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/sphtask)
