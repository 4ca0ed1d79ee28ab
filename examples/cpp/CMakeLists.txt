# A program of another project that uses an installed creepkit (docs/cmake-package.md):
#   cmake --install build/release --prefix P
#   cmake -S examples/cpp -B build/example -DCMAKE_PREFIX_PATH=P && cmake --build build/example
#   build/example/mean_d2 tests/data/foreign/lammps_tri_wrapped.dump 0 10 1.8
cmake_minimum_required(VERSION 3.25)
project(creepkit_example_mean_d2 LANGUAGES CXX)

find_package(creepkit 0.1 REQUIRED COMPONENTS io analysis)

add_executable(mean_d2 main.cpp)
target_link_libraries(mean_d2 PRIVATE creepkit::io creepkit::analysis)
