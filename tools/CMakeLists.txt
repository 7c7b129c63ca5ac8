add_library(hopslope_tools
  src/report.cpp
  src/batch.cpp
  src/commands.cpp
  src/cmd_bench.cpp
)
target_include_directories(hopslope_tools PUBLIC include)
target_compile_definitions(hopslope_tools PRIVATE HOPSLOPE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_package(Threads REQUIRED)
target_link_libraries(hopslope_tools PUBLIC hopslope_engine_api hopslope_scenarios nlohmann_json::nlohmann_json
  Threads::Threads PRIVATE hopslope_warnings)

add_executable(hopslope hopslope_main.cpp)
target_link_libraries(hopslope PRIVATE hopslope_tools CLI11::CLI11 hopslope_warnings)
