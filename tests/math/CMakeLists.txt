# tests of the math layer
