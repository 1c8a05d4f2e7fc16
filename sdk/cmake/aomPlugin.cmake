# aom_add_plugin(<name> SOURCES <file>... [VERSION <x.y.z>]
#                [LINK_LIBRARIES <target>...] [OUTPUT_DIRECTORY <dir>] [NO_INSTALL])
#
# Builds one plugin library (a MODULE loaded by the host at run time). The
# plugins it exports are the AOM_PLUGIN lines in its sources. VERSION defaults
# to the enclosing project's version and is what `aom plugins` shows.
# Output: OUTPUT_DIRECTORY, else AOM_PLUGIN_OUTPUT_DIRECTORY, else the current
# binary folder. Point AOM_PLUGIN_PATH (or the config's plugin_paths) at it.
function(aom_add_plugin name)
  cmake_parse_arguments(ARG "NO_INSTALL" "VERSION;OUTPUT_DIRECTORY" "SOURCES;LINK_LIBRARIES" ${ARGN})
  if(NOT ARG_SOURCES)
    message(FATAL_ERROR "aom_add_plugin(${name}): SOURCES is empty; list the files with the AOM_PLUGIN lines")
  endif()
  if(ARG_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "aom_add_plugin(${name}): unknown arguments ${ARG_UNPARSED_ARGUMENTS}; "
                        "accepted: SOURCES VERSION LINK_LIBRARIES OUTPUT_DIRECTORY NO_INSTALL")
  endif()
  set(version "${ARG_VERSION}")
  if(NOT version)
    set(version "${PROJECT_VERSION}")
  endif()
  if(NOT version)
    set(version "0.0.0")
  endif()
  set(out "${ARG_OUTPUT_DIRECTORY}")
  if(NOT out AND AOM_PLUGIN_OUTPUT_DIRECTORY)
    set(out "${AOM_PLUGIN_OUTPUT_DIRECTORY}")
  endif()
  if(NOT out)
    set(out "${CMAKE_CURRENT_BINARY_DIR}")
  endif()

  add_library(${name} MODULE ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE aom::sdk ${ARG_LINK_LIBRARIES})
  target_compile_definitions(${name} PRIVATE AOM_PLUGIN_VERSION="${version}")
  # Hidden by default: a plugin exports its descriptor table and nothing else,
  # so two plugins never clash on symbol names. --no-undefined turns a missing
  # symbol into a link error here instead of a load error on a user's machine.
  set_target_properties(${name} PROPERTIES
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY "${out}")
  target_link_options(${name} PRIVATE -Wl,--no-undefined)
  if(NOT ARG_NO_INSTALL)
    if(NOT AOM_PLUGIN_INSTALL_DIR)
      set(AOM_PLUGIN_INSTALL_DIR lib/aom/plugins)
    endif()
    install(TARGETS ${name} LIBRARY DESTINATION ${AOM_PLUGIN_INSTALL_DIR} COMPONENT plugins)
  endif()
endfunction()
