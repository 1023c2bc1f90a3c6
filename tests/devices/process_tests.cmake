# Running device processes against hostile datagrams (label `devices`): each
# gets 100,000 invalid datagrams on its UDP port from robustness_test.py.
# Ports and DDS domains are per test, so ctest -j2 cannot cross-talk.
set(_robust_env "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1")
set(_robust_domain 200)
set(_robust_port 47300)
foreach(target plant sensor-gateway actuator-gateway)
  add_test(NAME devices_robustness_${target}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/robustness_test.py
                   ${CMAKE_BINARY_DIR}/bin ${target} ${_robust_domain} ${_robust_port})
  set_tests_properties(devices_robustness_${target} PROPERTIES LABELS devices TIMEOUT 240
                       ENVIRONMENT "${_robust_env}")
  math(EXPR _robust_domain "${_robust_domain} + 1")
  math(EXPR _robust_port "${_robust_port} + 10")
endforeach()

add_test(NAME devices_executables_cli
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/executables_test.py ${CMAKE_BINARY_DIR}/bin)
set_tests_properties(devices_executables_cli PROPERTIES LABELS devices TIMEOUT 120
                     ENVIRONMENT "${_robust_env}")

# The three device processes together over real UDP and DDS.
add_test(NAME devices_process_chain
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/chain_test.py ${CMAKE_BINARY_DIR}/bin
                 ${_robust_domain} ${_robust_port})
set_tests_properties(devices_process_chain PROPERTIES LABELS devices TIMEOUT 120
                     ENVIRONMENT "${_robust_env}")

# The systemd units under deploy/ start what the build makes, with options it takes.
add_test(NAME devices_deploy_units
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/deploy_test.py ${CMAKE_BINARY_DIR}/bin
                 ${PROJECT_SOURCE_DIR}/deploy)
set_tests_properties(devices_deploy_units PROPERTIES LABELS devices TIMEOUT 60
                     ENVIRONMENT "${_robust_env}")
