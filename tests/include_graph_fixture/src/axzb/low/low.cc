// Fixture: the lower layer includes the upper one (not allowed) and its own
// internal header (allowed).
#include "axzb/low/internal/detail.h"
#include "axzb/high/public.h"
