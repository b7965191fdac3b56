add_subdirectory(study)
add_subdirectory(pareto)
add_subdirectory(stress)
add_subdirectory(rwmi)
