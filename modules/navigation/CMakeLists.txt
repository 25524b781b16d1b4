# Logic only: the navigation controls live in the rendering plugin's panes.
add_subdirectory(logic)
