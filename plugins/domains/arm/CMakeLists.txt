add_subdirectory(moveit)
