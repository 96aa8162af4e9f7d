# tests of the control layer
