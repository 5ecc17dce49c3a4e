asv_module(executive DEPS asv_planning)

# The default method library (MethodLibrary::DefaultText()) is executive/methods.yaml,
# embedded at configure time as scenarios/CMakeLists.txt embeds the scenarios:
# editing the YAML re-runs CMake and rebuilds, so the binary needs no data file.
set(_yaml ${CMAKE_CURRENT_SOURCE_DIR}/methods.yaml)
file(READ ${_yaml} _methods_text)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/method_library_default.cc)
file(CONFIGURE OUTPUT ${_gen} CONTENT
"// Generated from executive/methods.yaml by executive/CMakeLists.txt. Do not edit.
#include <string_view>

#include \"asv/executive/method_library.h\"

namespace asv::executive {

std::string_view MethodLibrary::DefaultText() {
  return R\"asv_yaml(@_methods_text@)asv_yaml\";
}

}  // namespace asv::executive
" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_yaml})
target_sources(asv_executive PRIVATE ${_gen})
