/* edmd.c: the EDMD core as one translation unit; see edmd.h for the model and the algorithm.
 * The parts are separate files for the reader and included here in order, so that the
 * compiler sees (and inlines across) all of them, exactly as when they were one file. */
#include "internal.h"

#include "queue.c"
#include "flight.c"
#include "events.c"
#include "api.c"
