find_package(benchmark REQUIRED)
add_executable(castaway_bench bench_planning.cpp)
target_link_libraries(castaway_bench PRIVATE castaway::castaway castaway_warnings benchmark::benchmark)
