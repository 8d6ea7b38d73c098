# tests/xdmf: a real XDMF reader (libXdmf 3 from Debian's libxdmf-dev) for tests/cli/xdmf.py. Built
# without the project's flags (it is not project code, and its headers are not -Wextra clean); when
# the library is absent the CLI test says it skipped.
find_path(XDMF_INCLUDE_DIR XdmfReader.hpp)
find_library(XDMF_LIBRARY NAMES Xdmf PATHS /usr/lib/x86_64-linux-gnu/xdmf/serial NO_DEFAULT_PATH)
find_library(XDMF_CORE_LIBRARY NAMES XdmfCore PATHS /usr/lib/x86_64-linux-gnu/xdmf/serial NO_DEFAULT_PATH)
find_package(LibXml2 QUIET)
if(XDMF_INCLUDE_DIR AND XDMF_LIBRARY AND XDMF_CORE_LIBRARY AND LibXml2_FOUND)
  add_executable(xdmf_read xdmf_read.cpp)
  target_include_directories(xdmf_read SYSTEM PRIVATE ${XDMF_INCLUDE_DIR} ${LIBXML2_INCLUDE_DIRS})
  target_link_libraries(xdmf_read PRIVATE ${XDMF_LIBRARY} ${XDMF_CORE_LIBRARY} ${LIBXML2_LIBRARIES})
  set(SPHTASK_XDMF_READER $<TARGET_FILE:xdmf_read> PARENT_SCOPE)
else()
  message(STATUS "libXdmf not found (Debian: libxdmf-dev): the XDMF test will skip")
  set(SPHTASK_XDMF_READER none PARENT_SCOPE)
endif()
