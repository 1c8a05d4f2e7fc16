# One folder per plugin library.
add_subdirectory(fixtures)
