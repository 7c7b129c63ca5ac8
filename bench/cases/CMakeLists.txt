# The benchmark cases (engine cases, the core's fast paths, the dt accuracy study), shared
# by the Google Benchmark suite in bench/ and by `hopslope bench`: always built, since the
# tool needs them even where the Google Benchmark suite is not built.
add_library(hopslope_bench_cases bench_cases.cpp)
target_include_directories(hopslope_bench_cases PUBLIC include)
target_link_libraries(hopslope_bench_cases PUBLIC hopslope_run PRIVATE hopslope_warnings)
