add_subdirectory(rwmi)
