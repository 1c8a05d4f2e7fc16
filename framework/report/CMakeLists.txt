# aom_report: pictures of the model and the pages of a run folder:
# report.html (summary, SVG plots, a three.js viewer) and the comparison page.
# OpenCV for the pictures, nlohmann json and yaml-cpp to read the folder.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(nlohmann_json 3 REQUIRED)
find_package(yaml-cpp REQUIRED)

# The viewer's script: three.js and OrbitControls from the npm registry at the
# versions web/package-lock.json pins, installed into the build folder by
# `npm ci` (never into the source tree) and bundled with web/viewer.js by
# esbuild into one minified script, which the library embeds. Building needs
# npm and the registry once (npm's cache serves later builds); the reports
# need neither.
find_program(AOM_NPM npm)
if(NOT AOM_NPM)
  message(FATAL_ERROR "npm not found: the report's 3-D viewer bundles three.js from the npm registry at build time. "
                      "Install it with scripts/install-deps.sh (Debian packages nodejs and npm), or set AOM_NPM to npm's path.")
endif()
set(web_src ${CMAKE_CURRENT_SOURCE_DIR}/web)
set(web_out ${CMAKE_CURRENT_BINARY_DIR}/web)
set(npm_stamp ${web_out}/node_modules/.aom-npm-ci.stamp)
add_custom_command(OUTPUT ${npm_stamp}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${web_out}
  COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/package.json ${web_src}/package-lock.json ${web_out}
  COMMAND ${AOM_NPM} ci --ignore-scripts --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${npm_stamp}
  WORKING_DIRECTORY ${web_out}
  DEPENDS ${web_src}/package.json ${web_src}/package-lock.json
  COMMENT "npm ci: three.js and esbuild for the report viewer (framework/report/web/package-lock.json)"
  VERBATIM)
add_custom_command(OUTPUT ${web_out}/viewer_bundle.js
  COMMAND ${CMAKE_COMMAND} -E copy ${web_src}/viewer.js ${web_out}/viewer.js
  COMMAND ${web_out}/node_modules/.bin/esbuild viewer.js --bundle --minify --format=iife
          --target=es2020 --legal-comments=eof --log-level=warning --outfile=viewer_bundle.js
  WORKING_DIRECTORY ${web_out}
  DEPENDS ${web_src}/viewer.js ${npm_stamp}
  COMMENT "esbuild: the report viewer with three.js"
  VERBATIM)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${web_out}/viewer_bundle.js -DOUT=${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp
          -P ${web_src}/embed_script.cmake
  DEPENDS ${web_out}/viewer_bundle.js ${web_src}/embed_script.cmake
  VERBATIM)

add_library(aom_report STATIC
  src/model_views.cpp
  src/run_folder.cpp
  src/html.cpp
  src/svg_plot.cpp
  src/summary.cpp
  src/run_plots.cpp
  src/theta_plot.cpp
  src/ply_file.cpp
  src/viewer.cpp
  src/report_html.cpp
  src/compare_html.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/viewer_script.cpp)
target_include_directories(aom_report PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(aom_report PUBLIC aom::sdk PRIVATE opencv_core opencv_imgproc opencv_imgcodecs
                      nlohmann_json::nlohmann_json yaml-cpp)
set_target_properties(aom_report PROPERTIES POSITION_INDEPENDENT_CODE ON)
