# lib/control: the paper's mathematics. Eigen and the standard library only:
# no I/O, no threads, no logging, no DDS.
add_library(smcpc_control STATIC
  src/abs_model.cpp
  src/controller.cpp
  src/network_loop.cpp
  src/observer_gain.cpp
  src/observer_history.cpp
  src/predictor.cpp
  src/reference.cpp)
target_include_directories(smcpc_control PUBLIC include)
target_link_libraries(smcpc_control PUBLIC Eigen3::Eigen PRIVATE smcpc_warnings)
