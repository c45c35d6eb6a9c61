# A vendor's project with ihi as a subdirectory (a git submodule, say): no tests, no CLI built.
cmake_minimum_required(VERSION 3.22)
project(ihi_consumer_subdir LANGUAGES C CXX)
add_subdirectory(${IHI_SOURCE_DIR} ihi)
add_executable(consumer_cpp ../consumer.cpp)
target_link_libraries(consumer_cpp PRIVATE ihi::ihi)
add_executable(consumer_c ../consumer.c)
target_link_libraries(consumer_c PRIVATE ihi::ihi_c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99)
