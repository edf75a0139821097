# The plant is the independent truth: it links only the plain data types of
# firmware/interfaces, never the control core.
add_subdirectory(plant)
add_subdirectory(experiment)
add_subdirectory(nodes)
add_subdirectory(campaign)
