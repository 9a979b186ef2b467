# A project using facet at build time, as a user would: find the installed package, generate C++
# and SPIR-V from paint.facet, call the model from C++ and embed its shaders. Built against an
# installed facet by tests/package (docs/BUILD.md):
#   cmake -S examples/consumer -B build-consumer -DCMAKE_PREFIX_PATH=<facet's install prefix>
cmake_minimum_required(VERSION 3.21)
project(facet_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(facet 0.1 CONFIG REQUIRED)

add_executable(app main.cpp)
facet_add_shaders(app FILES paint.facet TARGETS cpp spirv)

enable_testing()
add_test(NAME app COMMAND app)
facet_add_consistency_test(paint_consistency FILES paint.facet COUNT 20000)
