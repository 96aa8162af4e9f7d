# tests of the estimation layer
