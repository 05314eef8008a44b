/* main.c: stub of the emolip command-line program, being written. */
#include "emolip.h"
#include <stdio.h>
int main(void) { printf("emolip %s\n", emolip_version_string()); return 0; }
