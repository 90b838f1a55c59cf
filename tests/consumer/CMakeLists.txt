# A program outside the flextrack tree that uses the installed package: the README example.
cmake_minimum_required(VERSION 3.20)
project(flextrack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(flextrack REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE flextrack::flextrack)
