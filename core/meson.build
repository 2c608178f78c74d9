# SPDX-License-Identifier: MIT
# core is two static libraries (core/README.md):
#  - engine/ (regolith_engine): the soft-sphere DEM engine; libm, GSL's RNG and OpenMP only;
#  - sim/ (regolith_sim): the Brazil-nut experiment on it (scenes, pour, runs, beds, run files);
#    the engine, HDF5 and inih.
# core_dep is both (what scaling/, render/, pipelines/ and the tests link); engine_dep the
# engine alone. error/ (regolith_error, error_dep) is the one error mechanism under them all.
subdir('error')
subdir('engine')
subdir('sim')
