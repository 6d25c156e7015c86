// Fixture: a public header of the lower layer, including nothing above it.
