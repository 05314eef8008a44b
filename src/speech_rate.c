/* speech_rate.c: stub, being written. */
#include "internal.h"
