add_subdirectory(ilqg)
