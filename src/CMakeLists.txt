# SPDX-License-Identifier: MIT
# Layers, lowest first (docs/ARCHITECTURE.md): core → io, synth → (later: analysis, tf,
# render) → apps. Each layer is its own static library and links only the layers below.
add_subdirectory(core)
add_subdirectory(io)
add_subdirectory(synth)

add_library(volsig INTERFACE)
target_link_libraries(volsig INTERFACE volsig_core volsig_io volsig_synth)
