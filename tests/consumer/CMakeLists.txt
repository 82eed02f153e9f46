cmake_minimum_required(VERSION 3.22)
project(sphaml_consumer LANGUAGES CXX)
# The version asked of the installed package (a test asks for another minor and expects a refusal).
set(SPHAML_WANTED 0.2 CACHE STRING "the sphaml version find_package asks for")
find_package(sphaml ${SPHAML_WANTED} REQUIRED)
add_executable(sphaml_consumer main.cpp)
target_link_libraries(sphaml_consumer PRIVATE sphaml::sphaml)
