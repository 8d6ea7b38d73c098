# Every scheme's solvers compile in its folder's register.cpp (a new folder is picked up here).
file(GLOB scheme_units CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemes/*/register.cpp)
add_library(sphtask_tasks STATIC
  cells/cell_grid.cpp
  cells/cell_tree.cpp
  graph/task_graph.cpp
  schemes/registry.cpp
  solver/checkpoint.cpp
  ${scheme_units})
target_link_libraries(sphtask_tasks PUBLIC sphtask_flags TBB::tbb fmt::fmt)
