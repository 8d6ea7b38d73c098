find_package(doctest REQUIRED)

# One doctest main shared by all C++ test executables.
add_library(sphtask_test_main STATIC test_main.cpp)
target_link_libraries(sphtask_test_main PUBLIC doctest::doctest sphtask_flags)

# sphtask_test(<name> SOURCES ... LIBS ... [LABELS ...]): a doctest executable registered with ctest.
function(sphtask_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE sphtask_test_main ${T_LIBS})
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES
    ENVIRONMENT "SPHTASK_BIN=$<TARGET_FILE:sphtask>"
    LABELS "${T_LABELS}")
endfunction()


add_subdirectory(io)
add_subdirectory(xdmf)
add_subdirectory(api)
add_subdirectory(unit)
add_subdirectory(physics)
add_subdirectory(cli)
add_subdirectory(bench)
