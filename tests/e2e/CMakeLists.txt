# End-to-end tests (label e2e): `smcpc launch` starts the real processes on
# loopback; see launch_test.py. Each case has its own DDS domain and UDP
# ports. The realtime cases run alone (RUN_SERIAL): they check deadlines, and
# another test's build-up of load on the two cores is not what they measure.
set(_e2e_env "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1")
set(_e2e_domain 160)
set(_e2e_port 47700)
set(_e2e_cases
    lockstep-table-fastdds lockstep-table-cyclonedds lockstep-table-mixed
    lockstep-paper-fastdds lockstep-paper-cyclonedds lockstep-paper-mixed
    lockstep-30 realtime sigint kill-gateway kill-recorder-fastdds
    kill-recorder-cyclonedds kill-sensor kill-cloud bad-config two-hosts
    impaired-paper-fastdds impaired-paper-cyclonedds impaired-paper-mixed impaired-table
    kernel-loss-fastdds kernel-loss-cyclonedds kernel-loss-mixed kernel-loss-realtime
    two-runs-fastdds two-runs-cyclonedds)
foreach(case ${_e2e_cases})
  add_test(NAME e2e_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/launch_test.py
                   ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${case} ${case} ${_e2e_domain} ${_e2e_port})
  set_tests_properties(e2e_${case} PROPERTIES LABELS e2e TIMEOUT 600 ENVIRONMENT "${_e2e_env}")
  if(case MATCHES "^(realtime|sigint|kill-gateway|kill-recorder-.*|kill-sensor|kill-cloud|kernel-loss-realtime)$")
    set_tests_properties(e2e_${case} PROPERTIES RUN_SERIAL TRUE)
  endif()
  math(EXPR _e2e_domain "${_e2e_domain} + 1")
  math(EXPR _e2e_port "${_e2e_port} + 10")
endforeach()

# Three hosts on a LAN of their own (lan_test.py): network namespaces joined
# by a bridge, one launcher per host, transport.network: lan with multicast
# or with unicast peers, per vendor and mixed.
foreach(mode multicast peers)
  foreach(vendor fastdds cyclonedds mixed)
    set(case lan-${mode}-${vendor})
    add_test(NAME e2e_${case}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lan_test.py
                     ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/work/${case} ${case} ${_e2e_domain} ${_e2e_port})
    set_tests_properties(e2e_${case} PROPERTIES LABELS e2e TIMEOUT 600 ENVIRONMENT "${_e2e_env}")
    math(EXPR _e2e_domain "${_e2e_domain} + 1")
    math(EXPR _e2e_port "${_e2e_port} + 10")
  endforeach()
endforeach()
# nftables in cloud-b's host drops one UDP datagram in five: still equal.
add_test(NAME e2e_lan-loss-mixed
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/lan_test.py
                 ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/work/lan-loss-mixed lan-loss-mixed ${_e2e_domain} ${_e2e_port})
set_tests_properties(e2e_lan-loss-mixed PROPERTIES LABELS e2e TIMEOUT 600 ENVIRONMENT "${_e2e_env}")
