# Transport tests (label `transport`): the contract suite per backend, and
# process-level tests with real DDS between processes, mixed vendors included.
add_executable(transport_contract_tests contract_test.cpp lan_test.cpp network_profiles_test.cpp)
target_link_libraries(transport_contract_tests PRIVATE smcpc_transport smcpc_scenario_transport GTest::gtest_main
                                               smcpc_warnings)
# Fast DDS 2.9 (built with statistics) trips ASan's new-delete-type-mismatch
# inside the library when a DataWriter is deleted (docs/transport.md#sanitizer-suppression); that one check
# only, and only for these tests.
gtest_discover_tests(transport_contract_tests
  PROPERTIES LABELS transport TIMEOUT 120
             ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1"
  DISCOVERY_TIMEOUT 60)

add_executable(transport_probe probe.cpp)
target_link_libraries(transport_probe PRIVATE smcpc_transport smcpc_warnings)

# Real DDS between two processes, per vendor and mixed (both directions).
set(_probe_env "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1")
set(_domain 150)
set(_vendors)
if(SMCPC_HAVE_FASTDDS)
  list(APPEND _vendors fastdds)
endif()
if(SMCPC_HAVE_CYCLONEDDS)
  list(APPEND _vendors cyclonedds)
endif()
foreach(pub ${_vendors})
  foreach(sub ${_vendors})
    if(pub STREQUAL sub)
      set(_name transport_process_${pub})
    else()
      set(_name transport_mixed_${pub}_to_${sub})
    endif()
    add_test(NAME ${_name}
             COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/process_test.py
                     $<TARGET_FILE:transport_probe> pair ${pub} ${sub} ${_domain})
    set_tests_properties(${_name} PROPERTIES LABELS transport TIMEOUT 180 ENVIRONMENT "${_probe_env}")
    math(EXPR _domain "${_domain} + 1")
  endforeach()
  add_test(NAME transport_signal_shutdown_${pub}
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/process_test.py
                   $<TARGET_FILE:transport_probe> signal ${pub} ${_domain})
  set_tests_properties(transport_signal_shutdown_${pub} PROPERTIES LABELS transport TIMEOUT 60
                       ENVIRONMENT "${_probe_env}")
  math(EXPR _domain "${_domain} + 1")
endforeach()

# Publishes forged commands into a run (tests/e2e/secure_test.py).
add_executable(transport_intruder intruder.cpp)
target_link_libraries(transport_intruder PRIVATE smcpc_transport smcpc_scenario_transport
                                         smcpc_warnings)

# DDS Security's stalled handshakes and participant renewal (Fast DDS 2.9):
# a renewed participant is matched again; a handshake that cannot end is
# counted. Fast DDS leaks libcrypto objects on handshakes that fail
# (docs/transport.md#sanitizer-suppression): the stalled one does.
if(SMCPC_HAVE_FASTDDS AND SMCPC_HAVE_CYCLONEDDS)
  add_executable(transport_secure_renewal_tests secure_renewal_test.cpp)
  target_link_libraries(transport_secure_renewal_tests PRIVATE smcpc_transport smcpc_security
                                                       OpenSSL::Crypto GTest::gtest_main smcpc_warnings)
  gtest_discover_tests(transport_secure_renewal_tests
    PROPERTIES LABELS transport TIMEOUT 120
               ENVIRONMENT "ASAN_OPTIONS=new_delete_type_mismatch=0:detect_leaks=1;LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/e2e/lsan-fastdds-security.supp"
    DISCOVERY_TIMEOUT 60)
endif()
