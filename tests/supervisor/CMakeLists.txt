# tests of the supervisor layer
