# One folder per plugin library.
add_subdirectory(fixtures)
add_subdirectory(sim)
add_subdirectory(table_cluster)
add_subdirectory(opencv_features)
add_subdirectory(registration)
add_subdirectory(loop_optimizers)
foreach(library feasibility push_planners task_scorers meshers)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${library}/CMakeLists.txt)
    add_subdirectory(${library})
  endif()
endforeach()
# Real data and real hardware: replay of recordings, the person-in-the-loop
# arm, live cameras (built only when their driver library is found).
foreach(library replay manual_arm kinect openni2)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${library}/CMakeLists.txt)
    add_subdirectory(${library})
  endif()
endforeach()
