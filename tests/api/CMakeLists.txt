sphtask_test(test_api SOURCES test_api.cpp LIBS sphtask::sphtask sphtask_io)
