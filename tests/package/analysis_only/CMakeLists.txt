# A consumer of the installed package that asks for the analysis component only: configured with HDF5,
# Boost and nlohmann_json hidden (CMAKE_DISABLE_FIND_PACKAGE_*), it shows that the analysis needs none of them
# (tests/package/CMakeLists.txt).
cmake_minimum_required(VERSION 3.25)
project(creepkit_analysis_only_consumer LANGUAGES CXX)

find_package(creepkit REQUIRED COMPONENTS analysis)
foreach(_target IN ITEMS creepkit::types creepkit::analysis)
  if(NOT TARGET ${_target})
    message(FATAL_ERROR "COMPONENTS analysis did not define ${_target}")
  endif()
endforeach()
foreach(_target IN ITEMS creepkit::io HDF5::HDF5 nlohmann_json::nlohmann_json Boost::headers)
  if(TARGET ${_target})
    message(FATAL_ERROR "COMPONENTS analysis brought ${_target}")
  endif()
endforeach()

add_executable(affine_field_d2 main.cpp)
target_link_libraries(affine_field_d2 PRIVATE creepkit::analysis)
