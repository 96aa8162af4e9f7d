# One library per layer of DESIGN.md, bottom to top; a layer links only those below it:
# math -> models, regions -> learning -> estimation, control, theory, planning -> supervisor -> sim -> scenario.
add_subdirectory(math)
add_subdirectory(theory)
add_subdirectory(models)
add_subdirectory(regions)
add_subdirectory(learning)
add_subdirectory(estimation)
add_subdirectory(control)
add_subdirectory(planning)
add_subdirectory(supervisor)
add_subdirectory(sim)
add_subdirectory(scenario)
