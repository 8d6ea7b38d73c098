add_library(sphtask_tasks STATIC
  particles.cpp
  cell_grid.cpp
  task_graph.cpp
  hydro_solver.cpp)
target_link_libraries(sphtask_tasks PUBLIC sphtask_flags TBB::tbb PRIVATE fmt::fmt)
