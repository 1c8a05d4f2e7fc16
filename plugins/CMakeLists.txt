# One folder per plugin library.
add_subdirectory(fixtures)
add_subdirectory(sim)
