// Fixture: an internal header of the lower layer.
