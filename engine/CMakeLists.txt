# Engine modules, in dependency order (each may only use the ones above it).
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(render)
add_subdirectory(synth)
add_subdirectory(recon)
add_subdirectory(graph)
add_subdirectory(eval)
add_subdirectory(pipeline)
