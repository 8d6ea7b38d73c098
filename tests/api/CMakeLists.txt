sphtask_test(test_api SOURCES test_api.cpp LIBS sphtask::sphtask sphtask_io)
sphtask_test(test_restart SOURCES test_restart.cpp LIBS sphtask::sphtask sphtask_io)
