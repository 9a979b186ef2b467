// Planted: the generator reaching up into the runtime.
#include "facet/runtime/check.h"
