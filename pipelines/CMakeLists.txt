add_subdirectory(rwmi)
add_subdirectory(dem_demo)
