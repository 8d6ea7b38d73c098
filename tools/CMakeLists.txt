add_executable(sphtask sphtask_main.cpp default_scene.cpp)
target_link_libraries(sphtask PRIVATE sphtask::engine sphtask_flags CLI11::CLI11 fmt::fmt)
