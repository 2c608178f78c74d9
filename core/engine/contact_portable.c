/* SPDX-License-Identifier: MIT
 * The contact kernels (contact_kernels.h) compiled for portable. contact.c picks the widest set
 * this CPU runs; every set gives the same bits (tests/core/test_threads.c checks it). */
#include "contact_batch.h"

#define KERNEL_NAME portable
#include "contact_kernels.h"
