add_executable(example-solve-c1 solve_c1.cpp)
target_link_libraries(example-solve-c1 PRIVATE sphaml::sphaml sphaml_warnings)
add_executable(example-quad-precision quad_precision.cpp)
target_link_libraries(example-quad-precision PRIVATE sphaml::sphaml sphaml_warnings)
