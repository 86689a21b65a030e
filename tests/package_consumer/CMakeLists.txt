# A separate project that uses an installed rovsmc the way a user's vehicle software would.
cmake_minimum_required(VERSION 3.22)
project(rovsmc_consumer LANGUAGES CXX)
find_package(rovsmc 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE rovsmc::rovsmc)
