# GoogleTest suites per stage; snapshot tests; the error corpus; fuzz targets.
add_subdirectory(runtime)
