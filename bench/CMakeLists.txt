find_package(benchmark REQUIRED)
add_executable(rocket6_bench bench_core.cpp)
target_link_libraries(rocket6_bench PRIVATE rocket6_cadac rocket6_output benchmark::benchmark)
target_compile_definitions(rocket6_bench PRIVATE ROCKET6_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
