add_executable(sphtask sphtask_main.cpp default_scene.cpp task_output.cpp)
target_link_libraries(sphtask PRIVATE sphtask::sphtask sphtask_flags CLI11::CLI11 fmt::fmt)
install(TARGETS sphtask RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
