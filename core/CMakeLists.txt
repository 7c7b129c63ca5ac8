# hopslope_core: the paper's model, the shared hopper physics and the compensator.
# Knows nothing of any engine SDK.
add_library(hopslope_core
  src/params.cpp
  src/model.cpp
  src/core_model.cpp
  src/core_batch.cpp
  src/thread_pool.cpp
  src/core3d.cpp
  src/compensator.cpp
  src/slope_estimator.cpp
  src/hop_cycle.cpp
  src/leg_atan2.cpp
  src/random.cpp
)
target_include_directories(hopslope_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:include>)
find_package(Threads REQUIRED)
target_link_libraries(hopslope_core PUBLIC Eigen3::Eigen Threads::Threads PRIVATE hopslope_warnings)
# The public headers are C++20 (std::numbers, std::span): so is every dependant.
target_compile_features(hopslope_core PUBLIC cxx_std_20)
