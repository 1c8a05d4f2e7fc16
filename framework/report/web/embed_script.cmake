# cmake -DIN=bundle.js -DOUT=viewer_script.cpp -P embed_script.cmake: the
# bundled viewer as one C++ raw string, returned by viewerScript().
file(READ ${IN} text)
set(delimiter "aom_viewer_js")
string(FIND "${text}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} holds the raw-string delimiter ')${delimiter}\"'; choose another in ${CMAKE_CURRENT_LIST_FILE}")
endif()
string(FIND "${text}" "</script" closing)
if(NOT closing EQUAL -1)
  message(FATAL_ERROR "${IN} holds '</script', which would end the page's inline script early")
endif()
file(WRITE ${OUT}.tmp "// Generated from ${IN} by ${CMAKE_CURRENT_LIST_FILE}; do not edit.\n"
  "#include \"viewer.hpp\"\n"
  "namespace aom::report {\n"
  "const char* viewerScript() {\n"
  "  static const char* const script = R\"${delimiter}(${text})${delimiter}\";\n"
  "  return script;\n"
  "}\n"
  "}  // namespace aom::report\n")
file(RENAME ${OUT}.tmp ${OUT})
