# tests of the sim layer
