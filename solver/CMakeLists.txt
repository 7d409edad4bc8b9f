# The solver library: every module under src/<module>/ is part of lbdem::core.
file(GLOB_RECURSE LBDEM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(lbdem_core ${LBDEM_CORE_SOURCES})
add_library(lbdem::core ALIAS lbdem_core)
target_include_directories(lbdem_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(lbdem_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX lbdem_arch
  PRIVATE lbdem_warnings)
target_compile_definitions(lbdem_core PUBLIC LBDEM_VERSION="${PROJECT_VERSION}")

add_executable(lbdem app/main.cpp)
target_link_libraries(lbdem PRIVATE lbdem::core CLI11::CLI11 lbdem_warnings)
