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
    kill-recorder-cyclonedds kill-sensor kill-cloud bad-config two-hosts clock-skew
    impaired-paper-fastdds impaired-paper-cyclonedds impaired-paper-mixed impaired-table
    kernel-loss-fastdds kernel-loss-cyclonedds kernel-loss-mixed kernel-loss-realtime
    two-runs-fastdds two-runs-cyclonedds)
# One case of `script`: its own DDS domain and UDP ports (the next free).
function(smcpc_e2e_case script case)
  add_test(NAME e2e_${case}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                   ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/work/${case} ${case} ${_e2e_domain} ${_e2e_port})
  set_tests_properties(e2e_${case} PROPERTIES LABELS e2e TIMEOUT 600 ENVIRONMENT "${_e2e_env}")
  math(EXPR domain "${_e2e_domain} + 1")
  math(EXPR port "${_e2e_port} + 10")
  set(_e2e_domain ${domain} PARENT_SCOPE)
  set(_e2e_port ${port} PARENT_SCOPE)
endfunction()

foreach(case ${_e2e_cases})
  smcpc_e2e_case(launch_test.py ${case})
  if(case MATCHES "^(realtime|sigint|kill-gateway|kill-recorder-.*|kill-sensor|kill-cloud|kernel-loss-realtime|clock-skew)$")
    set_tests_properties(e2e_${case} PROPERTIES RUN_SERIAL TRUE)
  endif()
endforeach()

# Three hosts on a LAN of their own (lan_test.py): network namespaces joined
# by a bridge, one launcher per host, transport.network: lan with multicast
# or with unicast peers, per vendor and mixed; and lan-loss-mixed and
# lan-loss-realtime, where nftables in cloud-b's host drops one UDP datagram
# in five (realtime runs alone: a loaded machine makes its own misses); and
# lan-deploy-*, where each host runs its deploy/ units instead of a launcher.
foreach(mode multicast peers)
  foreach(vendor fastdds cyclonedds mixed)
    smcpc_e2e_case(lan_test.py lan-${mode}-${vendor})
  endforeach()
endforeach()
smcpc_e2e_case(lan_test.py lan-loss-mixed)
foreach(vendor fastdds cyclonedds)
  smcpc_e2e_case(lan_test.py lan-deploy-${vendor})
endforeach()
smcpc_e2e_case(lan_test.py lan-loss-realtime)
set_tests_properties(e2e_lan-loss-realtime PROPERTIES RUN_SERIAL TRUE)

# DDS Security (secure_test.py): security init, a secure lockstep launch equal
# to simulate while intruders publish commands, a capture of its own loopback
# without names in clear, per vendor; secure mixed vendors refused. The
# Fast DDS case starts only through the start barrier's participant renewal
# (docs/security.md#fast-dds).
foreach(case secure-cyclonedds secure-mixed secure-fastdds)
  smcpc_e2e_case(secure_test.py ${case})
  set_tests_properties(e2e_${case} PROPERTIES ENVIRONMENT
    "${_e2e_env};LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan-fastdds-security.supp")
endforeach()
