# aom_sweep: experiments over variants x objects x seeds (`aom sweep`): the
# sweep file, its cells, the local runner, Slurm job arrays, statistics and
# the results files. Needs only the framework core (no PCL, CGAL, MuJoCo).
find_package(nlohmann_json 3 REQUIRED)
add_library(aom_sweep STATIC
  src/statistics.cpp
  src/sweep_file.cpp
  src/plan.cpp
  src/cell_record.cpp
  src/runner.cpp
  src/results.cpp
  src/report_html.cpp
  src/revision.cpp
  src/slurm.cpp)
target_include_directories(aom_sweep PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(aom_sweep PUBLIC aom::framework nlohmann_json::nlohmann_json PRIVATE aom_report)
set_target_properties(aom_sweep PROPERTIES POSITION_INDEPENDENT_CODE ON)

# The git revision this build is made from, recorded with every cell: HEAD
# when CMake last ran, read from .git without a git process. CMake runs
# again when HEAD, the branch or the reflog change, so a commit or checkout
# followed by a build updates it. Uncommitted changes are not seen.
set(git_dir ${PROJECT_SOURCE_DIR}/.git)
set(AOM_BUILD_REVISION unknown)
if(EXISTS ${git_dir}/HEAD)
  file(STRINGS ${git_dir}/HEAD head LIMIT_COUNT 1)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/HEAD)
  foreach(file logs/HEAD packed-refs)
    if(EXISTS ${git_dir}/${file})
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/${file})
    endif()
  endforeach()
  if(head MATCHES "^ref: (.+)$")
    set(ref ${CMAKE_MATCH_1})
    if(EXISTS ${git_dir}/${ref})
      file(STRINGS ${git_dir}/${ref} AOM_BUILD_REVISION LIMIT_COUNT 1)
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${git_dir}/${ref})
    elseif(EXISTS ${git_dir}/packed-refs)
      file(STRINGS ${git_dir}/packed-refs packed REGEX " ${ref}$")
      string(REGEX REPLACE " .*" "" AOM_BUILD_REVISION "${packed}")
    endif()
  elseif(head MATCHES "^[0-9a-f]+$")
    set(AOM_BUILD_REVISION ${head})
  endif()
endif()
set_source_files_properties(src/revision.cpp PROPERTIES COMPILE_DEFINITIONS
  "AOM_SWEEP_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";AOM_SWEEP_BUILD_REVISION=\"${AOM_BUILD_REVISION}\"")
