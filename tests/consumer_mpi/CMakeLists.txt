cmake_minimum_required(VERSION 3.22)
project(sphaml_consumer_mpi LANGUAGES C CXX) # C: FindMPI's C interface
find_package(sphaml 0.2 REQUIRED COMPONENTS mpi)
add_executable(sphaml_consumer_mpi main.cpp)
target_link_libraries(sphaml_consumer_mpi PRIVATE sphaml::mpi)
