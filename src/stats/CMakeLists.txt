# SPDX-License-Identifier: MIT
add_library(volsig_stats STATIC
  measures.cpp
  pipeline.cpp
)
target_link_libraries(volsig_stats PUBLIC volsig_deriv volsig_hist PRIVATE volsig_warnings)
