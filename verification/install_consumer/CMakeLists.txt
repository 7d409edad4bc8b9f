# Requirement (issue 14 item 5): `cmake --install` exports the library so that another CMake
# project finds it with find_package(lbdem) and links lbdem::core. The test installs this build
# into a temporary prefix, builds consumer/ against it (nothing from the source tree on its
# include path) and checks what the consumer prints.
add_test(NAME install_consumer
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${CMAKE_CXX_COMPILER} ${CMAKE_COMMAND} "${CMAKE_CXX_FLAGS}")
set_tests_properties(install_consumer PROPERTIES LABELS fast TIMEOUT 180)
