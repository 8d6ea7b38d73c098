sphtask_test(test_conservation SOURCES test_conservation.cpp LIBS sphtask::sphtask)
sphtask_test(test_determinism SOURCES test_determinism.cpp LIBS sphtask::sphtask sphtask_io)
sphtask_test(test_pathological SOURCES test_pathological.cpp LIBS sphtask::sphtask)
sphtask_test(test_time_bins SOURCES test_time_bins.cpp LIBS sphtask::sphtask)
