# A program on the installed hedcut package:
#   cmake -S examples/convert -B build-example -DCMAKE_PREFIX_PATH=/where/hedcut/is/installed
cmake_minimum_required(VERSION 3.22)
project(hedcut_convert_example LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
find_package(hedcut 0.1 REQUIRED)
add_executable(hedcut-convert-example main.cpp)
# The example reads and writes its pictures with OpenCV's imgcodecs, which the hedcut
# package finds (OpenCVModules::imgcodecs) but does not itself link.
target_link_libraries(hedcut-convert-example PRIVATE hedcut::job OpenCVModules::imgcodecs)
