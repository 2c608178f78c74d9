/* SPDX-License-Identifier: MIT
 * The contact kernels (contact_kernels.h) compiled for avx512. contact.c picks the widest set
 * this CPU runs; every set gives the same bits (tests/core/test_threads.c checks it). */
#include "contact_batch.h"
#pragma GCC target("avx512f,avx512dq,avx512vl,prefer-vector-width=512")
#define KERNEL_NAME avx512
#include "contact_kernels.h"
