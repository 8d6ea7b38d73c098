add_executable(sphtask sphtask_main.cpp default_scene.cpp task_output.cpp)
target_link_libraries(sphtask PRIVATE sphtask::sphtask sphtask_flags CLI11::CLI11 fmt::fmt)
install(TARGETS sphtask RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The README's C++ snippet, compiled against the public API (not run): the README cannot drift
# from the API without the build failing (tests/cli/readme_blocks.py ties the two texts together).
add_executable(readme_embedding examples/readme/embedding.cpp)
target_link_libraries(readme_embedding PRIVATE sphtask::sphtask sphtask_flags)

# tools/hot_spots' sampling profiler, preloaded into a run (Linux on x86-64 or AArch64). Not in
# sanitizer builds, whose runtime must be the first library loaded.
if(CMAKE_SYSTEM_NAME STREQUAL "Linux" AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|aarch64" AND NOT SPHTASK_SANITIZE)
  add_library(sphtask_sampler MODULE hot_spots_sampler.cpp)
  target_compile_options(sphtask_sampler PRIVATE -Wall -Wextra -O2)
endif()
