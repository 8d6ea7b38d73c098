# A program that embeds sphtask, built against an installed package:
#   cmake -S tools/examples/embed -B build-embed -DCMAKE_PREFIX_PATH=<sphtask install prefix>
cmake_minimum_required(VERSION 3.22)
project(sphtask_embed LANGUAGES CXX)
find_package(sphtask 0.1 CONFIG REQUIRED)
add_executable(embed embed.cpp)
target_link_libraries(embed PRIVATE sphtask::sphtask)
