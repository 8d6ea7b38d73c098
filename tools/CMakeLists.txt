add_executable(sphtask sphtask_main.cpp default_scene.cpp task_output.cpp)
target_link_libraries(sphtask PRIVATE sphtask::sphtask sphtask_flags CLI11::CLI11 fmt::fmt)
install(TARGETS sphtask RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# The README's C++ snippet, compiled against the public API (not run): the README cannot drift
# from the API without the build failing (tests/cli/readme_blocks.py ties the two texts together).
add_executable(readme_embedding examples/readme/embedding.cpp)
target_link_libraries(readme_embedding PRIVATE sphtask::sphtask sphtask_flags)
