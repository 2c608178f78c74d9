# SPDX-License-Identifier: MIT
# regolith_error: the one error mechanism every library uses (include/dem_error.h); libc only.
error_inc = include_directories('include')
error_lib = static_library('regolith_error', files('error.c'), include_directories : error_inc)
error_dep = declare_dependency(link_with : error_lib, include_directories : error_inc)
