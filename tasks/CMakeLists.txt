# Every scheme's entry (register.cpp) and solvers (solvers_1d.cpp, _2d, _3d) compile in its folder
# (a new folder is picked up here).
file(GLOB scheme_units CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/schemes/*/register.cpp ${CMAKE_CURRENT_SOURCE_DIR}/schemes/*/solvers_?d.cpp)
add_library(sphtask_tasks STATIC
  cells/cell_grid.cpp
  cells/cell_tree.cpp
  comm/comm.cpp
  comm/domain.cpp
  graph/task_graph.cpp
  schemes/registry.cpp
  solver/checkpoint.cpp
  ${scheme_units})
target_link_libraries(sphtask_tasks PUBLIC sphtask_flags TBB::tbb fmt::fmt)
# Eigen: the IAD scheme's fixed-size moment matrices (schemes/iad/equations.hpp), header-only.
target_link_libraries(sphtask_tasks PRIVATE Eigen3::Eigen)
# Without Eigen's own SIMD: under -march=native its packets use fused multiply-adds in spite of
# -ffp-contract=off (_mm_fmadd_pd), so the IAD scheme's bits depended on the CPU flags of the
# build; and vector code of its own inside the IAD force loop's batch of pairs would keep that
# loop from running one pair per lane (loops/pair_loop.hpp). Public, so that a test including
# equations.hpp compiles it alike.
target_compile_definitions(sphtask_tasks PUBLIC EIGEN_DONT_VECTORIZE)
# comm/ is the only code that includes mpi.h (its C API: not the C++ bindings, which would need
# libmpi_cxx) and metis.h.
set(sphtask_metis OFF)
if(SPHTASK_MPI AND METIS_INCLUDE_DIR AND METIS_LIBRARY)
  set(sphtask_metis ON)
  target_include_directories(sphtask_tasks PRIVATE ${METIS_INCLUDE_DIR})
  target_link_libraries(sphtask_tasks PRIVATE ${METIS_LIBRARY})
endif()
if(SPHTASK_MPI)
  target_link_libraries(sphtask_tasks PUBLIC MPI::MPI_C)
endif()
set_source_files_properties(comm/comm.cpp comm/domain.cpp PROPERTIES COMPILE_DEFINITIONS
  "SPHTASK_MPI=$<BOOL:${SPHTASK_MPI}>;SPHTASK_METIS=$<BOOL:${sphtask_metis}>;OMPI_SKIP_MPICXX=1;MPICH_SKIP_MPICXX=1")
