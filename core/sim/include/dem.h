/* SPDX-License-Identifier: MIT
 * regolith core, the whole public API: the engine (dem_engine.h, core/engine) and the
 * experiment on it (dem_sim.h, core/sim). What scaling/, render/, pipelines/ and the tests
 * include; the engine's own files include dem_engine.h only. */
#ifndef REGOLITH_DEM_H
#define REGOLITH_DEM_H

#include "dem_engine.h"
#include "dem_sim.h"
#include "dem_rise.h"

#endif
