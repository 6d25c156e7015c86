// Fixture: a unit test may include any layer.
#include "axzb/high/public.h"
