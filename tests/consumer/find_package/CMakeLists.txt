# A vendor's project using an installed ihi: find_package(ihi) and nothing else of ours.
cmake_minimum_required(VERSION 3.22)
project(ihi_consumer LANGUAGES C CXX)
find_package(ihi 0.1 REQUIRED CONFIG)
add_executable(consumer_cpp ../consumer.cpp)
target_link_libraries(consumer_cpp PRIVATE ihi::ihi)
add_executable(consumer_c ../consumer.c)
target_link_libraries(consumer_c PRIVATE ihi::ihi_c)
set_target_properties(consumer_c PROPERTIES C_STANDARD 99)
