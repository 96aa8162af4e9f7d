add_subdirectory(dwell)
