/* pil_io.h on the host, so that the same program runs natively for comparison. */
#include <stdio.h>
#include <stdlib.h>

#include "pil_io.h"

void pil_write(const char *text) { fputs(text, stdout); }

void pil_exit(int code) { exit(code); }
