# One library per layer of DESIGN.md, bottom to top; a layer links only those below it.
add_subdirectory(math)
add_subdirectory(theory)
