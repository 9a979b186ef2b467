# GoogleTest suites per stage; snapshot tests (tests/in -> tests/out/<target>); the error
# corpus; fuzz targets. Every suite is registered with CTest.
include(GoogleTest)
foreach(suite generator terms errors fuzz runtime samples check scene lab traits layering faults mutation cli
              package accuracy)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${suite}/CMakeLists.txt)
    add_subdirectory(${suite})
  endif()
endforeach()
