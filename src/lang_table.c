/* lang_table.c: stub, being written. */
#include "internal.h"
