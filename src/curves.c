/* curves.c: stub, being written. */
#include "internal.h"
