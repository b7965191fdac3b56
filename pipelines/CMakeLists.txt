add_subdirectory(study)
add_subdirectory(pareto)
add_subdirectory(stability)
add_subdirectory(rwmi)
