// Fixture: a header in a folder the table does not list.
