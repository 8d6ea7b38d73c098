sphtask_test(test_kernel SOURCES test_kernel.cpp LIBS sphtask_tasks)
sphtask_test(test_interactions SOURCES test_interactions.cpp LIBS sphtask_tasks)
sphtask_test(test_solver SOURCES test_solver.cpp LIBS sphtask_tasks)
sphtask_test(test_parameters SOURCES test_parameters.cpp LIBS sphtask::sphtask)
