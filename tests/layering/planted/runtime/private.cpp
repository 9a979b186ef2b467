// Planted: a private header of another library.
#include "../samples/detmath.h"
