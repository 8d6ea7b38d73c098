# Benchmarks print figures; they are built with the tests but are not tests (no timing asserts).
add_executable(bench_graph bench_graph.cpp)
target_link_libraries(bench_graph PRIVATE sphtask_tasks sphtask_flags TBB::tbb)
add_executable(bench_steps bench_steps.cpp)
target_link_libraries(bench_steps PRIVATE sphtask::sphtask sphtask_flags)
add_executable(bench_interactions bench_interactions.cpp)
target_link_libraries(bench_interactions PRIVATE sphtask_tasks sphtask_flags)
