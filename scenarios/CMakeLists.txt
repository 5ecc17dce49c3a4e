# Embeds every scenarios/*.yaml into the asv_scenarios library (ScenarioCatalog()).
file(GLOB _yaml CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.yaml)
list(SORT _yaml)
set(_gen ${CMAKE_CURRENT_BINARY_DIR}/catalog_data.cc)
set(_entries "")
foreach(f ${_yaml})
  get_filename_component(_name ${f} NAME_WE)
  file(READ ${f} _text)
  string(APPEND _entries "    {\"${_name}\", R\"asv_yaml(${_text})asv_yaml\"},\n")
endforeach()
file(CONFIGURE OUTPUT ${_gen} CONTENT
"// Generated from scenarios/*.yaml by scenarios/CMakeLists.txt. Do not edit.
#include \"asv/core/scenario_catalog.h\"
namespace asv {
const std::vector<CatalogEntry>& ScenarioCatalog() {
  static const std::vector<CatalogEntry> kEntries = {
${_entries}  };
  return kEntries;
}
}  // namespace asv
" @ONLY)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_yaml})
add_library(asv_scenarios ${_gen} ${CMAKE_CURRENT_SOURCE_DIR}/resolve_scenario.cc)
target_link_libraries(asv_scenarios PUBLIC asv_core)
asv_apply_flags(asv_scenarios)
