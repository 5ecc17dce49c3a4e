# The `asv` binary: one file per command (src/cmd_*.cc), wired in src/main.cc.
# asv_app holds the commands so integration tests can call them in-process.
file(GLOB _cmd CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cc)
list(REMOVE_ITEM _cmd ${CMAKE_CURRENT_SOURCE_DIR}/src/main.cc)
add_library(asv_app ${_cmd})
target_include_directories(asv_app PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
set(_libs asv_scenarios)
foreach(m ${ASV_MODULES})
  if(TARGET asv_${m})
    list(APPEND _libs asv_${m})
  endif()
endforeach()
target_link_libraries(asv_app PUBLIC ${_libs} CLI11::CLI11 nlohmann_json::nlohmann_json)
asv_apply_flags(asv_app)

add_executable(asv src/main.cc)
target_link_libraries(asv PRIVATE asv_app)
asv_apply_flags(asv)
