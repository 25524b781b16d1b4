add_subdirectory(logic)
add_subdirectory(plugin)
