# SPDX-License-Identifier: MIT
# Layers, lowest first (docs/ARCHITECTURE.md): core → io, synth → hist → arcs, deriv → picture
# → stats → dist, study, tf → simplify → render → session, registry → server → apps. Each layer is its own static
# library and links only the layers below.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(synth)
add_subdirectory(hist)
add_subdirectory(arcs)
add_subdirectory(deriv)
add_subdirectory(picture)
add_subdirectory(stats)
add_subdirectory(dist)
add_subdirectory(study)
add_subdirectory(tf)
add_subdirectory(simplify)
add_subdirectory(render)
add_subdirectory(session)
add_subdirectory(registry)
add_subdirectory(server)

add_library(volsig INTERFACE)
target_link_libraries(volsig INTERFACE volsig_core volsig_io volsig_synth volsig_hist volsig_arcs
  volsig_deriv volsig_picture volsig_stats volsig_dist volsig_study volsig_tf volsig_simplify volsig_render
  volsig_session volsig_registry volsig_server)
