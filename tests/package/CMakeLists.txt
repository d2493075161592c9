# The installed package as another project sees it (tests/package/consumer): install, then
# configure, build and run the consumer against the install prefix only.
#   package_install_consumer   this build, installed whole (programs, libraries, data)
#   package_portable_consumer  the libraries rebuilt with THINFSI_NATIVE=OFF (no -march=native,
#                              as a distribution would build them), their development files
#                              installed alone
set(_consumer_args -DSOURCE=${PROJECT_SOURCE_DIR} -DCONSUMER=${CMAKE_CURRENT_SOURCE_DIR}/consumer
                   -DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
add_test(NAME package_install_consumer
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DINSTALL_FROM=${PROJECT_BINARY_DIR}
                 -DWORK=${CMAKE_CURRENT_BINARY_DIR}/install -DEXPECT_NATIVE=${THINFSI_NATIVE}
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(package_install_consumer PROPERTIES LABELS package TIMEOUT 300)
add_test(NAME package_portable_consumer
         COMMAND ${CMAKE_COMMAND} ${_consumer_args} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/portable
                 -DEXPECT_NATIVE=OFF -P ${CMAKE_CURRENT_SOURCE_DIR}/run_consumer.cmake)
set_tests_properties(package_portable_consumer PROPERTIES LABELS package TIMEOUT 900)
