// Fixture: a public header of the upper layer. Its include of the lower
// layer is allowed; that of the lower layer's internal header is not.
#include "axzb/low/low.h"
#include "axzb/low/internal/detail.h"
