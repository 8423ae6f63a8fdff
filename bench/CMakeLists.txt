find_package(benchmark REQUIRED)
add_executable(castaway_bench bench_planning.cpp)
target_link_libraries(castaway_bench PRIVATE castaway::castaway castaway_warnings benchmark::benchmark)
target_compile_definitions(castaway_bench PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(castaway_prediction_bench bench_prediction.cpp)
target_link_libraries(castaway_prediction_bench PRIVATE castaway::castaway castaway_warnings benchmark::benchmark)
add_executable(castaway_fields_bench bench_fields.cpp)
target_link_libraries(castaway_fields_bench PRIVATE castaway::castaway castaway_warnings benchmark::benchmark)
target_compile_definitions(castaway_fields_bench PRIVATE CASTAWAY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_executable(castaway_outputs_bench bench_outputs.cpp)
target_link_libraries(castaway_outputs_bench PRIVATE castaway::castaway castaway_warnings benchmark::benchmark)
# The window loops on each code path beside the machine's limits, and the table layouts they were
# chosen from; it reads the loops' private header (src/core/window_kernels.hpp) for the in-cache
# bound.
add_executable(castaway_windows_bench bench_windows.cpp bench_window_layouts.cpp)
target_link_libraries(castaway_windows_bench PRIVATE castaway::core castaway_warnings benchmark::benchmark)
target_include_directories(castaway_windows_bench PRIVATE ${PROJECT_SOURCE_DIR}/src/core)
